// EstimateSummary (estimator/estimate_io.h): what `estimate` prints.
#include <gtest/gtest.h>

#include <string>

#include "estimator/estimate_io.h"
#include "estimator/position_estimator.h"

namespace yardstick {
namespace {

EstimateResult ResultWith(const std::vector<InventoryStatus>& statuses, int frames_with_pose, int outside_schema) {
  EstimateResult result;
  for (size_t i = 0; i < statuses.size(); ++i) {
    InventoryEstimate code;
    code.item = "ITEM-" + std::to_string(i);
    code.payload = "YS1:I:" + code.item;
    code.status = statuses[i];
    result.inventory.push_back(code);
  }
  result.frames_with_pose = frames_with_pose;
  result.payloads_outside_schema = outside_schema;
  return result;
}

TEST(EstimateSummaryTest, CountsFramesPosesCodesAndLocated) {
  const EstimateResult result = ResultWith({InventoryStatus::kOk, InventoryStatus::kTooFewFrames, InventoryStatus::kOk,
                                            InventoryStatus::kNoGroundFrames, InventoryStatus::kDegenerate},
                                           17, 0);
  EXPECT_EQ(EstimateSummary(result, 23, "out/estimate.json"),
            "23 frames (17 with a drone pose), 5 inventory codes, 2 located -> out/estimate.json");
}

TEST(EstimateSummaryTest, NothingLocated) {
  EXPECT_EQ(EstimateSummary(ResultWith({}, 0, 0), 0, "e.json"),
            "0 frames (0 with a drone pose), 0 inventory codes, 0 located -> e.json");
  EXPECT_EQ(EstimateSummary(ResultWith({InventoryStatus::kNoCluster}, 3, 0), 4, "e.json"),
            "4 frames (3 with a drone pose), 1 inventory codes, 0 located -> e.json");
}

TEST(EstimateSummaryTest, TheSchemaLineOnlyWhenPayloadsWereOutsideTheSchema) {
  const std::string without = EstimateSummary(ResultWith({InventoryStatus::kOk}, 2, 0), 2, "x");
  EXPECT_EQ(without.find('\n'), std::string::npos) << without;
  EXPECT_EQ(without.find("schema"), std::string::npos) << without;
  const std::string with = EstimateSummary(ResultWith({InventoryStatus::kOk}, 2, 3), 2, "x");
  EXPECT_EQ(with,
            "2 frames (2 with a drone pose), 1 inventory codes, 1 located -> x\n"
            "3 decoded payloads were outside the YS1 schema and ignored");
}

}  // namespace
}  // namespace yardstick
