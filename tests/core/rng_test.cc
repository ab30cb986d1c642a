#include "core/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace yardstick {
namespace {

TEST(RngTest, SameSeedSameStream) {
  Rng a = MakeItemRng(7, "train", 3);
  Rng b = MakeItemRng(7, "train", 3);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.NextU64(), b.NextU64());
}

TEST(RngTest, StreamsAndIndicesDiffer) {
  std::set<uint64_t> firsts;
  for (const char* stream : {"train", "val", "test"}) {
    for (uint64_t index = 0; index < 100; ++index) firsts.insert(MakeItemRng(7, stream, index).NextU64());
  }
  firsts.insert(MakeItemRng(8, "train", 0).NextU64());
  EXPECT_EQ(firsts.size(), 301u);
}

TEST(RngTest, UniformIntCoversInclusiveRange) {
  Rng rng(1);
  std::set<int64_t> seen;
  for (int i = 0; i < 2000; ++i) {
    const int64_t v = rng.UniformInt(-2, 3);
    ASSERT_GE(v, -2);
    ASSERT_LE(v, 3);
    seen.insert(v);
  }
  EXPECT_EQ(seen.size(), 6u);
  EXPECT_EQ(rng.UniformInt(5, 5), 5);
}

TEST(RngTest, DistributionMoments) {
  Rng rng(42);
  constexpr int kN = 200000;
  double sum = 0, sum2 = 0, usum = 0;
  for (int i = 0; i < kN; ++i) {
    const double z = rng.Normal(1.0, 2.0);
    sum += z;
    sum2 += z * z;
    const double u = rng.Uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    usum += u;
  }
  const double mean = sum / kN;
  const double sd = std::sqrt(sum2 / kN - mean * mean);
  EXPECT_NEAR(mean, 1.0, 0.03);
  EXPECT_NEAR(sd, 2.0, 0.03);
  EXPECT_NEAR(usum / kN, 0.5, 0.005);
}

}  // namespace
}  // namespace yardstick
