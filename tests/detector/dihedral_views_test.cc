// The test-time views of the learned segmenter: each view undone gives back the frame, the
// eight are the eight symmetries of the square, and the average maps every view's
// probability back to frame coordinates before adding.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>

#include "detector/dihedral_views.h"

namespace yardstick {
namespace {

// 3 x 5 with distinct values, so every symmetry moves some value.
cv::Mat Asymmetric() {
  cv::Mat m(3, 5, CV_32FC1);
  for (int i = 0; i < m.rows * m.cols; ++i) m.at<float>(i / m.cols, i % m.cols) = float(i);
  return m;
}

bool Equal(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

TEST(DihedralViewsTest, EachViewUndoneIsTheFrame) {
  const cv::Mat m = Asymmetric();
  for (int v = 0; v < kDihedralViews; ++v) {
    const cv::Mat viewed = ToDihedralView(m, v);
    const bool transposed = v == 3 || v >= 5;
    EXPECT_EQ(viewed.size(), transposed ? cv::Size(3, 5) : cv::Size(5, 3)) << "view " << v;
    EXPECT_TRUE(Equal(FromDihedralView(viewed, v), m)) << "view " << v;
  }
}

TEST(DihedralViewsTest, TheEightViewsAreTheEightSymmetries) {
  const cv::Mat m = Asymmetric();
  std::set<std::vector<float>> seen;
  for (int v = 0; v < kDihedralViews; ++v) {
    const cv::Mat viewed = ToDihedralView(m, v).clone();
    seen.insert(std::vector<float>(viewed.begin<float>(), viewed.end<float>()));
  }
  EXPECT_EQ(seen.size(), 8u);
  cv::Mat expected;
  cv::rotate(m, expected, cv::ROTATE_180);
  EXPECT_TRUE(Equal(ToDihedralView(m, 4), expected));
  cv::rotate(m, expected, cv::ROTATE_90_CLOCKWISE);
  EXPECT_TRUE(Equal(ToDihedralView(m, 5), expected));
  cv::rotate(m, expected, cv::ROTATE_90_COUNTERCLOCKWISE);
  EXPECT_TRUE(Equal(ToDihedralView(m, 6), expected));
}

TEST(DihedralViewsTest, AnEquivariantMapAveragesToItself) {
  const cv::Mat m = Asymmetric();
  for (int views = 1; views <= kDihedralViews; ++views) {
    const cv::Mat mean = AverageOverDihedralViews(m, views, [](const cv::Mat& view) { return view.clone(); });
    ASSERT_EQ(mean.size(), m.size());
    EXPECT_LT(cv::norm(mean, m, cv::NORM_INF), 1e-5) << views << " views";  // (views * x) / views, in float
  }
}

TEST(DihedralViewsTest, EachViewIsMappedBackBeforeAveraging) {
  // A "net" that always marks its input's left column: seen in the left-right mirror, that is
  // the frame's right column, so two views give half on both outer columns.
  const auto left_column = [](const cv::Mat& view) {
    cv::Mat p(view.size(), CV_32FC1, cv::Scalar(0));
    p.col(0).setTo(1.0);
    return p;
  };
  const cv::Mat m = Asymmetric();
  const cv::Mat two = AverageOverDihedralViews(m, 2, left_column);
  ASSERT_EQ(two.size(), m.size());
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x)
      EXPECT_FLOAT_EQ(two.at<float>(y, x), (x == 0 || x == m.cols - 1) ? 0.5f : 0.0f) << y << "," << x;
  }
  // The transposed view marks the frame's top row; four views: 2/4 on the left column (the
  // identity and the top-bottom mirror), 1/4 on the right column and on the top row.
  const cv::Mat four = AverageOverDihedralViews(m, 4, left_column);
  EXPECT_FLOAT_EQ(four.at<float>(1, 0), 0.5f);
  EXPECT_FLOAT_EQ(four.at<float>(1, m.cols - 1), 0.25f);
  EXPECT_FLOAT_EQ(four.at<float>(0, 2), 0.25f);
  EXPECT_FLOAT_EQ(four.at<float>(0, 0), 0.75f);
  EXPECT_FLOAT_EQ(four.at<float>(2, 2), 0.0f);
}

TEST(DihedralViewsTest, RejectsViewCountsOutsideTheGroup) {
  const cv::Mat m = Asymmetric();
  const auto same = [](const cv::Mat& view) { return view.clone(); };
  EXPECT_THROW(AverageOverDihedralViews(m, 0, same), std::invalid_argument);
  EXPECT_THROW(AverageOverDihedralViews(m, kDihedralViews + 1, same), std::invalid_argument);
  EXPECT_THROW(ToDihedralView(m, kDihedralViews), std::invalid_argument);
}

TEST(DihedralViewsTest, RejectsAMapOfAnotherSize) {
  const cv::Mat m = Asymmetric();
  EXPECT_THROW(AverageOverDihedralViews(m, 1, [](const cv::Mat&) { return cv::Mat(2, 2, CV_32FC1, cv::Scalar(0)); }),
               std::invalid_argument);
}

}  // namespace
}  // namespace yardstick
