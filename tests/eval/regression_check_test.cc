#include "eval/regression_check.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/json_io.h"
#include "core/rng.h"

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
  const Json baseline = MakeBaseline(report);
  for (const FigureCheck& c : CompareWithBaseline(report, baseline, "b")) EXPECT_FALSE(c.regressed()) << c.key;
}

TEST(RegressionCheckTest, ErrorsRegressUpwardsCountsDownwards) {
  const Json baseline = MakeBaseline(Report(0.12, 40));  // no per-code errors: 10% (0.012 m), 2 codes
  auto regressed = [&](const Json& report, const std::string& key) {
    for (const FigureCheck& c : CompareWithBaseline(report, baseline, "b")) {
      if (c.key == key) return c.regressed();
    }
    ADD_FAILURE() << "no figure " << key;
    return false;
  };
  EXPECT_FALSE(regressed(Report(0.131, 40), "proposed/datazone/ippe/mean_m"));
  EXPECT_TRUE(regressed(Report(0.133, 40), "proposed/datazone/ippe/mean_m"));
  EXPECT_FALSE(regressed(Report(0.01, 40), "proposed/datazone/ippe/mean_m"));  // better is fine
  EXPECT_FALSE(regressed(Report(0.12, 38), "proposed/datazone/ippe/located"));
  EXPECT_TRUE(regressed(Report(0.12, 37), "proposed/datazone/ippe/located"));
}

TEST(RegressionCheckTest, MissingFiguresRegress) {
  const Json baseline = MakeBaseline(Report(0.12, 40));
  const Json empty_report = {{"cells", Json::array()}};
  for (const FigureCheck& c : CompareWithBaseline(empty_report, baseline, "b")) EXPECT_TRUE(c.regressed());
  EXPECT_THROW(CompareWithBaseline(Report(0.1, 1), Json::object(), "b"), InputError);
}

TEST(RegressionCheckTest, ABaselineWithoutFiguresIsRefused) {
  const Json empty = {{"format", "yardstick-baseline"}, {"version", 2}, {"figures", Json::object()}};
  try {
    CompareWithBaseline(Report(0.1, 1), empty, "b.json");
    FAIL() << "an empty baseline checks nothing and must not pass";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'figures' is empty"), std::string::npos) << e.what();
  }
}

// A row of an ablation report whose codes' errors are `scale` times heavy-tailed draws (a few
// codes far off, as the EPnP rows of paper_yard have), with its figures from those errors.
Json Row(const std::string& variant, const std::string& pnp, double scale, uint64_t seed) {
  Rng rng = MakeItemRng(seed, "row", 0);
  Json per_code = Json::array();
  std::vector<double> errors;
  for (int i = 0; i < 50; ++i) {
    const double e = scale * std::exp(rng.Normal(0.0, 1.0)) * (rng.Bernoulli(0.06) ? 20.0 : 1.0);
    errors.push_back(e);
    per_code.push_back({{"marker", "I" + std::to_string(i)}, {"status", "ok"}, {"error_m", e}});
  }
  double mean = 0.0, squares = 0.0;
  for (double e : errors) mean += e / 50;
  for (double e : errors) squares += (e - mean) * (e - mean);
  std::sort(errors.begin(), errors.end());
  return {{"variant", variant},
          {"keypoints", "datazone"},
          {"pnp", pnp},
          {"mean_m", mean},
          {"sd_m", std::sqrt(squares / 49)},
          {"median_m", (errors[24] + errors[25]) / 2},
          {"located", 50},
          {"per_code", per_code}};
}

// The paper_yard spread of scales: metres for EPnP, tenths of a millimetre for the best rows.
Json ScaledReport() {
  Json cells = Json::array(), beyond = Json::array();
  const double scales[] = {0.3, 0.1, 0.02, 0.005, 0.0015, 0.0002};
  uint64_t seed = 0;
  for (const char* variant : {"base", "proposed", "without_dbscan", "without_correction"}) {
    for (const char* pnp : {"epnp", "ippe"}) cells.push_back(Row(variant, pnp, scales[seed % 6], seed)), ++seed;
  }
  for (const char* key : {"proposed", "patterns", "best"}) {
    Json row = Row("?", "ippe", 0.00015, seed++);
    row["key"] = key;
    beyond.push_back(row);
  }
  return {{"cells", cells}, {"beyond_paper", beyond}};
}

TEST(RegressionCheckTest, EveryMeanFiveTimesWorseRegressesAndAnUnchangedReportPasses) {
  const Json current = ScaledReport();
  Json better = current;  // the baseline's report: every mean a fifth of today's
  for (Json& cell : better["cells"]) cell["mean_m"] = cell["mean_m"].get<double>() / 5;
  for (Json& row : better["beyond_paper"]) row["mean_m"] = row["mean_m"].get<double>() / 5;
  const Json baseline = MakeBaseline(better);
  int means = 0;
  for (const FigureCheck& c : CompareWithBaseline(current, baseline, "b")) {
    if (c.key.size() > 7 && c.key.compare(c.key.size() - 7, 7, "/mean_m") == 0) {
      ++means;
      EXPECT_TRUE(c.regressed()) << c.key << ": " << c.baseline << " + " << c.tolerance << " vs " << c.current;
    } else {
      EXPECT_FALSE(c.regressed()) << c.key;
    }
  }
  EXPECT_EQ(means, 11);
  for (const FigureCheck& c : CompareWithBaseline(current, MakeBaseline(current), "b"))
    EXPECT_FALSE(c.regressed()) << c.key;
}

TEST(RegressionCheckTest, TolerancesFollowTheSpreadWithinTheirBounds) {
  const std::vector<double> tight(50, 0.01);  // no spread: the relative floor
  EXPECT_DOUBLE_EQ(FigureTolerance("mean_m", 0.01, tight, "k"), kRelativeFloor * 0.01);
  std::vector<double> wide;
  for (int i = 0; i < 50; ++i) wide.push_back(i % 10 == 0 ? 1.0 : 0.01);  // outliers: the cap
  EXPECT_DOUBLE_EQ(FigureTolerance("mean_m", 0.109, wide, "k"), kRelativeCap * 0.109);
  std::vector<double> moderate;  // mean 0.1 m, sd 0.1 m: the mean's standard error is 0.1 / sqrt(50)
  for (int i = 0; i < 50; ++i) moderate.push_back(i % 2 ? 0.2 : 0.0);
  const double t = FigureTolerance("mean_m", 0.1, moderate, "k");
  EXPECT_NEAR(t, kSpreadMultiple * 0.1 / std::sqrt(50.0), 0.2 * kSpreadMultiple * 0.1 / std::sqrt(50.0));
  EXPECT_GT(t, kRelativeFloor * 0.1);
  EXPECT_LT(t, kRelativeCap * 0.1);
  EXPECT_EQ(t, FigureTolerance("mean_m", 0.1, moderate, "k")) << "reproducible";
  EXPECT_DOUBLE_EQ(FigureTolerance("located", 50, moderate, "k"), kLocatedTolerance);
  EXPECT_DOUBLE_EQ(FigureTolerance("mean_m", 0.2, {}, "k"), kRelativeFloor * 0.2);
}

// The shipped nightly baseline guards every error figure against a doubling.
TEST(RegressionCheckTest, ShippedBaselineGuardsEveryErrorFigure) {
  const Json baseline =
      ReadJsonFile(std::filesystem::path(YARDSTICK_SOURCE_DIR) / "eval" / "baselines" / "paper_yard.json");
  ASSERT_FALSE(baseline["figures"].empty());
  for (const auto& [key, entry] : baseline["figures"].items()) {
    if (key.size() > 8 && key.compare(key.size() - 8, 8, "/located") == 0) continue;
    EXPECT_LT(entry["tolerance"].get<double>(), std::abs(entry["value"].get<double>()) + kAbsoluteFloorM) << key;
  }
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
