#pragma once

// A deliberate skip that ctest reports as "not run": the message starts with the marker
// tests/CMakeLists.txt matches. A plain GTEST_SKIP(), or a failed SetUpTestSuite, counts as a
// failure there (gtest's own "[  SKIPPED ]" line is printed by both).
#include <gtest/gtest.h>

#define YARDSTICK_SKIP() GTEST_SKIP() << "yardstick-skip: "
