// Site maps (--site-map): full poses of reference codes on walls or racks, read from JSON.
#include "estimator/pose/site_map.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/run_folder.h"

namespace yardstick {
namespace {

namespace fs = std::filesystem;

class SiteMapTest : public ::testing::Test {
 protected:
  fs::path Write(const std::string& text) {
    const fs::path path = fs::temp_directory_path() / ("yardstick_site_map_" + std::to_string(getpid()) + ".json");
    std::ofstream(path) << text;
    paths_.push_back(path);
    return path;
  }
  void TearDown() override {
    for (const fs::path& p : paths_) fs::remove(p);
  }
  std::vector<fs::path> paths_;
};

TEST_F(SiteMapTest, ReadsReferencesAndNamesBadFields) {
  const std::string identity = "[[1,0,0,2],[0,1,0,0],[0,0,1,1],[0,0,0,1]]";
  const SiteMap map = ReadSiteMap(Write(R"({"format": "yardstick-site-map", "version": 1, "references": [
      {"id": "W1", "side_m": 0.25, "T_world_marker": )" +
                                        identity + "}]}"));
  ASSERT_EQ(map.size(), 1u);
  EXPECT_DOUBLE_EQ(map.at("W1").side_m, 0.25);
  EXPECT_DOUBLE_EQ(map.at("W1").T_world_marker.translation().x(), 2.0);
  const auto message = [&](const std::string& text) {
    try {
      ReadSiteMap(Write(text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"({"format": "other", "references": []})").find("format"), std::string::npos);
  EXPECT_NE(
      message(R"({"format": "yardstick-site-map", "references": [{"id": "w-1", "side_m": 0.2, "T_world_marker": )" +
              identity + "}]}")
          .find("references[0].id"),
      std::string::npos);
  EXPECT_NE(message(R"({"format": "yardstick-site-map", "references": [{"id": "W1", "side_m": -1, "T_world_marker": )" +
                    identity + "}]}")
                .find("side_m"),
            std::string::npos);
  EXPECT_NE(
      message(
          R"({"format": "yardstick-site-map", "references": [{"id": "W1", "side_m": 0.2, "T_world_marker": [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}]})")
          .find("T_world_marker"),
      std::string::npos);
  EXPECT_NE(
      message(R"({"format": "yardstick-site-map", "references": [{"id": "W1", "side_m": 0.2, "T_world_marker": )" +
              identity + R"(}, {"id": "W1", "side_m": 0.2, "T_world_marker": )" + identity + "}]}")
          .find("twice"),
      std::string::npos);
}

// A run's markers.json (core/run_folder.h's format) is a site map of its ground markers.
TEST_F(SiteMapTest, ReadsARunsMarkersJson) {
  std::vector<MarkerRecord> markers(2);
  markers[0].id = "G0";
  markers[0].ground = true;
  markers[0].payload = "YS1:G:W7:+0:+0:+0:0:200";
  markers[0].side_m = 0.3;
  markers[0].mask_id = 1;
  markers[0].T_world_marker.translation() = Eigen::Vector3d(1.0, 2.0, 1.5);
  markers[1].id = "I1";
  markers[1].payload = "YS1:I:BOX";
  markers[1].side_m = 0.2;
  markers[1].mask_id = 2;
  const SiteMap map = ReadSiteMap(Write(DumpJson(MarkersFileJson(markers))));
  ASSERT_EQ(map.size(), 1u);
  EXPECT_EQ(map.at("W7").side_m, 0.3);
  EXPECT_EQ(map.at("W7").T_world_marker.translation(), Eigen::Vector3d(1.0, 2.0, 1.5));
  Json broken = MarkersFileJson(markers);
  broken["markers"][1]["side"] = "wide";
  try {
    ReadSiteMap(Write(DumpJson(broken)));
    ADD_FAILURE() << "a malformed markers.json is bad input";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("markers[1].side = \"wide\""), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace yardstick
