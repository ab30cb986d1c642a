// The back half's readers refuse a device or FIFO by name (exit 2): `eval score --estimate
// /dev/zero`, `estimate --site-map /dev/zero` and `--from-detections /dev/zero` ended in bad_alloc.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <functional>

#include "core/error.h"
#include "estimator/detections_io.h"
#include "estimator/estimate_io.h"
#include "estimator/pose/site_map.h"
#include "tests/support/input_error_message.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

TEST(BackHalfInputCapsTest, DevicesAndFifosAreRefusedByName) {
  const fs::path fifo = fs::temp_directory_path() / ("yardstick_input_caps_" + std::to_string(::getpid()));
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const fs::path& bad : {fs::path("/dev/zero"), fifo}) {
    const std::string kind = bad == fifo ? "is a FIFO" : "is a character device";
    EXPECT_NE(
        InputErrorMessage([&] { ReadDetectionsFile(bad); }).find("detections file '" + bad.string() + "' " + kind),
        std::string::npos);
    EXPECT_NE(InputErrorMessage([&] { ReadEstimatedPositions(bad); }).find("'" + bad.string() + "' " + kind),
              std::string::npos);
    EXPECT_NE(InputErrorMessage([&] { ReadSiteMap(bad); }).find("'" + bad.string() + "' " + kind), std::string::npos);
  }
  fs::remove(fifo);
}

}  // namespace
}  // namespace yardstick
