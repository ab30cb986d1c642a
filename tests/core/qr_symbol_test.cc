#include "core/qr_symbol.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "core/error.h"

namespace yardstick {
namespace {

// Finder pattern: dark 7x7 ring, light 5x5 ring, dark 3x3 centre.
void ExpectFinderAt(const QrSymbol& s, int col, int row) {
  for (int r = 0; r < 7; ++r) {
    for (int c = 0; c < 7; ++c) {
      const int ring = std::max(std::abs(r - 3), std::abs(c - 3));
      EXPECT_EQ(s.IsDark(col + c, row + r), ring != 2)
          << "finder at (" << col << "," << row << ") module " << c << "," << r;
    }
  }
}

TEST(QrSymbolTest, Version3LevelHLayout) {
  const QrSymbol s = EncodeQrSymbol("YS1:G:0:+0:+0:+0:0:200");
  ASSERT_EQ(s.modules, 29);
  ExpectFinderAt(s, 0, 0);
  ExpectFinderAt(s, 22, 0);
  ExpectFinderAt(s, 0, 22);
  // Alignment pattern centred on module (22, 22): dark centre, light ring, dark ring.
  for (int r = -2; r <= 2; ++r) {
    for (int c = -2; c <= 2; ++c) {
      const int ring = std::max(std::abs(r), std::abs(c));
      EXPECT_EQ(s.IsDark(22 + c, 22 + r), ring != 1);
    }
  }
  // Timing patterns alternate along row 6 and column 6.
  for (int i = 8; i <= 20; ++i) {
    EXPECT_EQ(s.IsDark(i, 6), i % 2 == 0);
    EXPECT_EQ(s.IsDark(6, i), i % 2 == 0);
  }
}

TEST(QrSymbolTest, RefusesPayloadsBeyondVersion3H) {
  EXPECT_NO_THROW(EncodeQrSymbol(std::string(35, 'A')));
  EXPECT_THROW(EncodeQrSymbol(std::string(36, 'A')), InputError);
  EXPECT_NO_THROW(EncodeQrSymbol(std::string(24, 'a')));  // byte mode holds 24 at 3-H
  EXPECT_THROW(EncodeQrSymbol(std::string(25, 'a')), InputError);
  EXPECT_THROW(EncodeQrSymbol(""), InputError);
}

}  // namespace
}  // namespace yardstick
