// RunProcess (core/subprocess.h): the child's exit code, 127 when it cannot start, and `quiet`
// sends its output to /dev/null.
#include "core/subprocess.h"

#include <gtest/gtest.h>

#include <string>

namespace yardstick {
namespace {

TEST(SubprocessTest, ReturnsTheChildsExitCode) {
  EXPECT_EQ(RunProcess({"/bin/true"}, /*quiet=*/true), 0);
  EXPECT_EQ(RunProcess({"/bin/false"}, /*quiet=*/true), 1);
  EXPECT_EQ(RunProcess({"/bin/sh", "-c", "exit 7"}, /*quiet=*/true), 7);
}

TEST(SubprocessTest, PassesTheArgumentsAsTheyAre) {
  EXPECT_EQ(RunProcess({"/bin/sh", "-c", "test \"$1\" = 'a b'", "sh", "a b"}, /*quiet=*/true), 0);
  EXPECT_EQ(RunProcess({"/bin/sh", "-c", "test \"$1\" = 'a b'", "sh", "a"}, /*quiet=*/true), 1);
}

TEST(SubprocessTest, AMissingProgramIs127) {
  EXPECT_EQ(RunProcess({"/nonexistent/yardstick-no-such-program"}, /*quiet=*/true), 127);
  // argv[0] is a path: a bare name is not looked up on PATH.
  EXPECT_EQ(RunProcess({"true"}, /*quiet=*/true), 127);
}

TEST(SubprocessTest, AChildKilledByASignalIsMinusOne) {
  EXPECT_EQ(RunProcess({"/bin/sh", "-c", "kill -9 $$"}, /*quiet=*/true), -1);
}

TEST(SubprocessTest, QuietSuppressesTheChildsOutput) {
  const char* command = "echo to-stdout; echo to-stderr >&2";
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunProcess({"/bin/sh", "-c", command}, /*quiet=*/true), 0);
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  // Not quiet: the same child's output reaches ours (the capture proves it could be seen).
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunProcess({"/bin/sh", "-c", command}, /*quiet=*/false), 0);
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "to-stdout\n");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "to-stderr\n");
}

}  // namespace
}  // namespace yardstick
