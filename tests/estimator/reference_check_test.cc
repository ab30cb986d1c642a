// The flight-level check of several reference codes (estimator/pose/reference_check.h): a code
// whose payload is wrong is outvoted by the others and left out of every pose; with only two
// codes no majority tells which is wrong, and nothing is rejected.
#include "estimator/pose/reference_check.h"

#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "core/option_error.h"
#include "core/payload.h"
#include "estimator/estimate_io.h"
#include "estimator/position_estimator.h"
#include "tests/support/synthetic_detections.h"

namespace yardstick {
namespace {

struct FloorCode {
  GroundPayload truth;    // where it lies
  GroundPayload payload;  // what it says
};

FloorCode Code(const std::string& id, int x_mm, int y_mm, int payload_dx_mm = 0) {
  FloorCode c;
  c.truth.id = id;
  c.truth.x_mm = x_mm;
  c.truth.y_mm = y_mm;
  c.payload = c.truth;
  c.payload.x_mm += payload_dx_mm;
  return c;
}

// An orbit past floor codes, each seen where it truly lies and decoded with its payload.
std::vector<FrameDetections> Flight(const std::vector<FloorCode>& codes, std::vector<Pose>* trajectory) {
  testing::SyntheticScene scene;
  scene.include_ground = false;
  scene.T_world_camera = testing::OrbitPoses(120, 0.8, 1.3, 0.0, 360.0, 1.6);
  *trajectory = scene.T_world_camera;
  std::vector<FrameDetections> frames = testing::SyntheticDetections(scene);  // no codes yet
  for (size_t f = 0; f < frames.size(); ++f) {
    for (const FloorCode& c : codes) {
      CodeDetection code;
      code.payload = FormatGroundPayload(c.payload);
      if (!testing::ProjectMarker(scene.camera, scene.T_world_camera[f], GroundMarkerPose(c.truth), 0.2, code))
        continue;
      frames[f].codes.push_back(code);
    }
  }
  return frames;
}

const ReferenceConsistency& Entry(const std::vector<ReferenceConsistency>& check, const FloorCode& code) {
  for (const ReferenceConsistency& c : check) {
    if (c.payload == FormatGroundPayload(code.payload)) return c;
  }
  throw std::runtime_error("no entry for " + code.payload.id);
}

// Camera position errors of the posed frames: (worst, posed frames).
std::pair<double, int> WorstPoseError(const EstimateResult& result, const std::vector<Pose>& trajectory) {
  double worst = 0.0;
  int posed = 0;
  for (const FrameEstimate& f : result.frames) {
    if (f.pose.status != FramePoseStatus::kOk) continue;
    ++posed;
    worst = std::max(worst, (f.pose.drone_position - trajectory[f.frame_index].translation()).norm());
  }
  return {worst, posed};
}

TEST(ReferenceCheckTest, AMisplacedCodeIsOutvotedAndLeftOut) {
  const FloorCode a = Code("A", 0, 0), b = Code("B", 250, 300), misplaced = Code("C", -250, 250, 300);
  std::vector<Pose> trajectory;
  const std::vector<FrameDetections> frames = Flight({a, b, misplaced}, &trajectory);
  const DetectionsHeader header = testing::SyntheticHeader(testing::SyntheticScene{});

  EstimatorOptions options;
  options.keypoints = KeypointSet::kDataZone;
  const EstimateResult largest_only = EstimatePositions(header, frames, options);
  EXPECT_TRUE(largest_only.reference_check.empty());  // the check runs with --all-references
  const auto [worst_unchecked, posed_unchecked] = WorstPoseError(largest_only, trajectory);
  EXPECT_GT(worst_unchecked, 0.2);  // frames whose largest code is the misplaced one

  options.references.all_references = true;
  const EstimateResult checked = EstimatePositions(header, frames, options);
  ASSERT_EQ(checked.reference_check.size(), 3u);
  const ReferenceConsistency& c = Entry(checked.reference_check, misplaced);
  EXPECT_EQ(c.status, ReferenceStatus::kInconsistent);
  EXPECT_GT(c.frames_compared, 20);
  EXPECT_NEAR(c.median_offset_m, 0.3, 0.05);
  EXPECT_EQ(Entry(checked.reference_check, a).status, ReferenceStatus::kConsistent);
  EXPECT_EQ(Entry(checked.reference_check, b).status, ReferenceStatus::kConsistent);
  const auto [worst_checked, posed_checked] = WorstPoseError(checked, trajectory);
  EXPECT_LT(worst_checked, 0.01);
  EXPECT_GT(posed_checked, 0.8 * posed_unchecked);  // frames with only the misplaced code are lost
  EXPECT_EQ(c.frames_outvoted, c.frames_voted);     // every frame with two others
  std::cout << "misplaced code: outvoted in " << c.frames_outvoted << " of " << c.frames_voted << " voted ("
            << c.frames_compared << " shared) frames, camera " << c.median_offset_m << " m off; worst pose error "
            << worst_unchecked << " m (largest code) -> " << worst_checked << " m (checked), posed frames "
            << posed_unchecked << " -> " << posed_checked << "\n";

  // Reported: in estimate.json and in the summary line.
  const Json doc = EstimateToJson(header, options, checked);
  ASSERT_TRUE(doc.contains("reference_check"));
  EXPECT_EQ(doc["reference_check"].size(), 3u);
  EXPECT_EQ(doc["summary"]["references_rejected"], 1);
  const std::string summary = EstimateSummary(checked, frames.size(), "e.json");
  EXPECT_NE(summary.find("reference " + FormatGroundPayload(misplaced.payload) + " disagrees"), std::string::npos)
      << summary;
  EXPECT_NE(summary.find("outvoted, not used"), std::string::npos);
}

TEST(ReferenceCheckTest, TwoDisagreeingCodesAreAConflictAndBothStay) {
  const FloorCode a = Code("A", 0, 0), misplaced = Code("C", -250, 250, 300);
  std::vector<Pose> trajectory;
  const std::vector<FrameDetections> frames = Flight({a, misplaced}, &trajectory);
  std::vector<ClassifiedCodes> classified;
  for (const FrameDetections& f : frames) classified.push_back(ClassifyCodes(f));
  const std::vector<ReferenceConsistency> check = CheckReferenceConsistency(
      frames, classified, testing::SyntheticScene{}.camera, KeypointSet::kDataZone, PnpMethod::kIppe, {}, {});
  ASSERT_EQ(check.size(), 2u);
  for (const ReferenceConsistency& c : check) {
    EXPECT_EQ(c.status, ReferenceStatus::kConflict) << c.payload;
    EXPECT_EQ(c.frames_voted, 0);
    EXPECT_EQ(c.frames_outvoted, 0);
    EXPECT_EQ(c.frames_disagreeing, c.frames_compared);
  }
  EXPECT_TRUE(RejectedReferences(check).empty());
}

TEST(ReferenceCheckTest, CodesThatAgreeAreConsistentAndChangeNothing) {
  const FloorCode a = Code("A", 0, 0), b = Code("B", 250, 300), c = Code("C", -250, 250);
  std::vector<Pose> trajectory;
  const std::vector<FrameDetections> frames = Flight({a, b, c}, &trajectory);
  EstimatorOptions options;
  options.keypoints = KeypointSet::kDataZone;
  options.references.all_references = true;
  const EstimateResult result = EstimatePositions(testing::SyntheticHeader(testing::SyntheticScene{}), frames, options);
  for (const ReferenceConsistency& r : result.reference_check) {
    EXPECT_EQ(r.status, ReferenceStatus::kConsistent) << r.payload;
    EXPECT_LT(r.median_offset_m, 0.01) << r.payload;
  }
  EXPECT_LT(WorstPoseError(result, trajectory).first, 0.01);
}

TEST(ReferenceCheckTest, OptionsNameTheBadField) {
  ReferenceCheckOptions options;
  options.min_frames_compared = 0;
  try {
    options.Check();
    FAIL() << "no error";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "min_frames_compared");
  }
  options = {};
  options.max_outvoted_share = 1.0;
  try {
    options.Check();
    FAIL() << "no error";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "max_outvoted_share");
  }
}

}  // namespace
}  // namespace yardstick
