#include "eval/regression_check.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace yardstick {
namespace {

Json Report(double mean, int located) {
  return {{"cells", Json::array({{{"variant", "proposed"},
                                  {"keypoints", "datazone"},
                                  {"pnp", "ippe"},
                                  {"mean_m", mean},
                                  {"sd_m", 0.05},
                                  {"median_m", 0.1},
                                  {"located", located}}})}};
}

TEST(RegressionCheckTest, BaselineOfTheSameReportPasses) {
  const Json report = Report(0.12, 40);
  const Json baseline = MakeBaseline(report, Json::object());
  for (const FigureCheck& c : CompareWithBaseline(report, baseline, "b")) EXPECT_FALSE(c.regressed()) << c.key;
}

TEST(RegressionCheckTest, ErrorsRegressUpwardsCountsDownwards) {
  const Json baseline = MakeBaseline(Report(0.12, 40), Json::object());  // tolerance 0.03 m, 2 codes
  auto regressed = [&](const Json& report, const std::string& key) {
    for (const FigureCheck& c : CompareWithBaseline(report, baseline, "b")) {
      if (c.key == key) return c.regressed();
    }
    ADD_FAILURE() << "no figure " << key;
    return false;
  };
  EXPECT_FALSE(regressed(Report(0.149, 40), "proposed/datazone/ippe/mean_m"));
  EXPECT_TRUE(regressed(Report(0.151, 40), "proposed/datazone/ippe/mean_m"));
  EXPECT_FALSE(regressed(Report(0.01, 40), "proposed/datazone/ippe/mean_m"));  // better is fine
  EXPECT_FALSE(regressed(Report(0.12, 38), "proposed/datazone/ippe/located"));
  EXPECT_TRUE(regressed(Report(0.12, 37), "proposed/datazone/ippe/located"));
}

TEST(RegressionCheckTest, MissingFiguresRegressAndTolerancesAreKept) {
  Json baseline = MakeBaseline(Report(0.12, 40), Json::object());
  baseline["figures"]["proposed/datazone/ippe/mean_m"]["tolerance"] = 0.5;
  const Json rewritten = MakeBaseline(Report(0.3, 40), baseline);
  EXPECT_DOUBLE_EQ(rewritten["figures"]["proposed/datazone/ippe/mean_m"]["tolerance"].get<double>(), 0.5);
  const Json empty_report = {{"cells", Json::array()}};
  for (const FigureCheck& c : CompareWithBaseline(empty_report, baseline, "b")) EXPECT_TRUE(c.regressed());
  EXPECT_THROW(CompareWithBaseline(Report(0.1, 1), Json::object(), "b"), InputError);
}

TEST(RegressionCheckTest, BeyondPaperRowsAreFigures) {
  const Json report = {
      {"cells", Json::array()},
      {"beyond_paper", {{{"key", "best"}, {"mean_m", 0.0016}, {"sd_m", 0.001}, {"median_m", 0.001}, {"located", 50}}}}};
  const auto figures = AblationFigures(report);
  ASSERT_EQ(figures.size(), 4u);
  EXPECT_EQ(figures[0].first, "beyond/best/mean_m");
  EXPECT_EQ(figures[3].first, "beyond/best/located");
}

}  // namespace
}  // namespace yardstick
