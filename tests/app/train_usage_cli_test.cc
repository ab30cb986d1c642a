// `yardstick train`'s usage errors, in every build (tests/train/ trains for real, only with
// YARDSTICK_BUILD_TRAINING).
#include <gtest/gtest.h>

#include "tests/support/cli_runner.h"

namespace yardstick {
namespace {

// With training: the missing dataset; without (-DYARDSTICK_BUILD_TRAINING=OFF): the message
// that this build has no training. Exit 2 either way.
TEST(TrainCliTest, MissingDatasetOrNoTrainingExitsTwo) {
  EXPECT_EQ(RunYardstick("train --dataset /nonexistent/yardstick --out /nonexistent/yardstick/model"), 2);
}

}  // namespace
}  // namespace yardstick
