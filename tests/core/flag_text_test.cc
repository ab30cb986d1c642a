// The text checks of seeds and rates on the command line (core/flag_text.h).
#include "core/flag_text.h"

#include <gtest/gtest.h>

namespace yardstick {
namespace {

TEST(FlagTextTest, SeedsAreWholeNumbersThatFit64Bits) {
  for (const char* good : {"0", "3", "18446744073709551615", "00042"}) EXPECT_EQ(CheckSeedText(good), "") << good;
  for (const char* bad :
       {"-1", "1e23", "18446744073709551616", "99999999999999999999", "", "3.5", "+3", " 3", "0x10", "nan"}) {
    EXPECT_NE(CheckSeedText(bad), "") << bad;
  }
}

TEST(FlagTextTest, RatesAreFiniteAndPositive) {
  for (const char* good : {"30", "29.97", "1e-3", "240"}) EXPECT_EQ(CheckPositiveFiniteText(good), "") << good;
  for (const char* bad : {"0", "-30", "nan", "inf", "-inf", "", "30fps", "1e999"})
    EXPECT_NE(CheckPositiveFiniteText(bad), "") << bad;
}

}  // namespace
}  // namespace yardstick
