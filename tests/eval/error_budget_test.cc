#include "eval/error_budget.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/world.h"
#include "eval/report_files.h"
#include "eval/sweep_results.h"

namespace yardstick {
namespace {

const std::vector<std::string> kCases = {
    "all_on", "all_off", "only:blur", "only:reference_code", "without:blur", "without:reference_code"};

// Trial errors of each case: a base per case plus +-d over two trials, so each cell's mean is
// the base and its 95% half-width is 1.96 * sd / sqrt(2).
MergedSweep BudgetSweep(double d, bool blur_alone_locates = true) {
  const std::vector<double> base = {0.10, 0.01, 0.04, 0.05, 0.07, 0.06};
  std::vector<Json> rows;
  const int trials = static_cast<int>(kCases.size()) * 2;
  for (int t = 0; t < trials; ++t) {
    const int cell = t / 2;
    const bool located = blur_alone_locates || kCases[cell] != "only:blur";
    rows.push_back({{"trial", t},
                    {"trials_total", trials},
                    {"cell", cell},
                    {"repeat", t % 2},
                    {"params", {{"case", kCases[cell]}}},
                    {"seed", t},
                    {"method", "paper"},
                    {"keypoints", "datazone"},
                    {"pnp", "epnp"},
                    {"frames", 6},
                    {"frames_with_pose", 6},
                    {"codes", 3},
                    {"located", located ? 3 : 0},
                    {"mean_m", located ? Json(base[cell] + (t % 2 ? d : -d)) : Json(nullptr)},
                    {"sd_m", 0.0},
                    {"median_m", 0.0},
                    {"max_m", 0.0}});
    // Every case's trials name their world; all_on's has the source on (what the budget takes apart).
    World world{.scene = "field", .scene_file = "scenes/field.yaml", .seed = static_cast<uint64_t>(t), .frames = 6};
    if (kCases[cell] == "all_on") world.field_sources = {{"blur", "3 px"}, {"reference_code", "5 mm"}};
    rows.back()["world"] = WorldToJson(world);
  }
  return MergeSweepRows(rows);
}

double Mean(const Json& f) { return f.at("mean_m").get<double>(); }
double Half(const Json& f) { return (f.at("ci95_m")[1].get<double>() - f.at("ci95_m")[0].get<double>()) / 2; }

TEST(ErrorBudgetTest, ContributionsAreDifferencesOfTheCases) {
  const double d = 0.005;
  const Json budget = ErrorBudgetJson(BudgetSweep(d).summary);
  ASSERT_FALSE(budget.is_null());
  EXPECT_EQ(budget.at("sources"), (Json{"blur", "reference_code"}));
  ASSERT_EQ(budget.at("settings").size(), 1u);
  const Json& s = budget.at("settings")[0];
  EXPECT_NEAR(Mean(s.at("all_on")), 0.10, 1e-12);
  EXPECT_NEAR(Mean(s.at("all_off")), 0.01, 1e-12);
  const Json& blur = s.at("sources")[0];
  EXPECT_EQ(blur.at("source"), "blur");
  EXPECT_NEAR(Mean(blur.at("alone")), 0.04 - 0.01, 1e-12);
  EXPECT_NEAR(Mean(blur.at("leave_one_out")), 0.10 - 0.07, 1e-12);
  // Two trials at +-d: sd = d * sqrt(2), half-width 1.96 d; a difference's is sqrt(2) times that.
  EXPECT_NEAR(Half(s.at("all_on")), 1.96 * d, 1e-12);
  EXPECT_NEAR(Half(blur.at("alone")), std::sqrt(2.0) * 1.96 * d, 1e-12);
  EXPECT_NEAR(Mean(s.at("floor")), 0.05, 1e-12);  // only:reference_code
}

TEST(ErrorBudgetTest, NamesTheWorldOfItsAllOnCase) {
  const Json budget = ErrorBudgetJson(BudgetSweep(0.005).summary);
  const std::string all_on = "field (scenes/field.yaml), 6 frames, seeds 0, 1: blur (3 px); reference_code (5 mm)";
  EXPECT_EQ(budget.at("world"), (Json{all_on}));
  EXPECT_NE(ErrorBudgetMarkdown(budget).find("World (all sources on):\n\n- " + all_on + "\n"), std::string::npos)
      << ErrorBudgetMarkdown(budget);
}

TEST(ErrorBudgetTest, ACaseThatLocatedNothingHasNoContribution) {
  const Json budget = ErrorBudgetJson(BudgetSweep(0.001, false).summary);
  const Json& blur = budget.at("settings")[0].at("sources")[0];
  EXPECT_TRUE(blur.at("only").is_null());
  EXPECT_TRUE(blur.at("alone").is_null());  // not 0 - all_off, which would read as a gain
  EXPECT_FALSE(blur.at("leave_one_out").is_null());
  EXPECT_NE(ErrorBudgetMarkdown(budget).find("| blur | - |"), std::string::npos);
}

TEST(ErrorBudgetTest, SweepsWithoutBudgetCasesGetNone) {
  std::vector<Json> rows;
  for (int t = 0; t < 2; ++t)
    rows.push_back({{"trial", t},
                    {"trials_total", 2},
                    {"cell", t},
                    {"repeat", 0},
                    {"params", {{"sensor.noise_sigma", t ? "8" : "1"}}},
                    {"seed", t},
                    {"method", "paper"},
                    {"keypoints", "datazone"},
                    {"pnp", "ippe"},
                    {"frames", 6},
                    {"frames_with_pose", 6},
                    {"codes", 3},
                    {"located", 3},
                    {"mean_m", 0.01},
                    {"sd_m", 0.0},
                    {"median_m", 0.0},
                    {"max_m", 0.0}});
  const MergedSweep merged = MergeSweepRows(rows);
  EXPECT_TRUE(ErrorBudgetJson(merged.summary).is_null());
  for (const OutputFile& f : SweepMergeFiles(merged)) EXPECT_EQ(f.name.find("error_budget"), std::string::npos);
}

TEST(ErrorBudgetTest, MergeWritesTheBudgetFiles) {
  const MergedSweep merged = BudgetSweep(0.002);
  std::vector<std::string> names;
  for (const OutputFile& f : SweepMergeFiles(merged)) names.push_back(f.name);
  for (const char* name : {"error_budget.json", "error_budget.md", "error_budget.png"})
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  const std::vector<uint8_t> png = ErrorBudgetPlot(ErrorBudgetJson(merged.summary));
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  EXPECT_EQ(png, ErrorBudgetPlot(ErrorBudgetJson(merged.summary)));  // deterministic bytes
  const std::string md = ErrorBudgetMarkdown(ErrorBudgetJson(merged.summary));
  EXPECT_NE(md.find("floor (only `reference_code`"), std::string::npos) << md;
  EXPECT_NE(md.find("| reference_code | 0.0400"), std::string::npos) << md;
}

}  // namespace
}  // namespace yardstick
