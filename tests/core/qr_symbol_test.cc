#include "core/qr_symbol.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include <opencv2/core.hpp>

#include "core/error.h"
#include "core/qr_decode.h"
#include "core/qr_raster.h"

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

TEST(QrSymbolTest, TheDefaultSpecIsThePapersCode) {
  const QrSymbol by_default = EncodeQrSymbol("YS1:I:PALLET-0042");
  const QrSymbol explicit_3h = EncodeQrSymbol("YS1:I:PALLET-0042", QrSpec{3, QrEcLevel::kH});
  EXPECT_EQ(by_default.spec, (QrSpec{3, QrEcLevel::kH}));
  EXPECT_EQ(by_default.dark, explicit_3h.dark);
  EXPECT_EQ(by_default.spec.Name(), "3-H");
}

// Every version and level at its own module count, with its finders where the version puts
// them, and ZXing reads the payload back at the level it was written with.
TEST(QrSymbolTest, EveryVersionAndLevelEncodesAtExactlyThatSizeAndDecodes) {
  const std::string payload = "YS1:I:7";  // fits version 1-H (10 alphanumeric characters)
  for (int version : {1, 2, 4, 6, 7, 10, 13, 25, 40}) {
    for (QrEcLevel level : {QrEcLevel::kL, QrEcLevel::kM, QrEcLevel::kQ, QrEcLevel::kH}) {
      const QrSpec spec{version, level};
      SCOPED_TRACE(spec.Name());
      const QrSymbol s = EncodeQrSymbol(payload, spec);
      ASSERT_EQ(s.modules, 17 + 4 * version);
      EXPECT_EQ(s.spec, spec);
      ExpectFinderAt(s, 0, 0);
      ExpectFinderAt(s, s.modules - 7, 0);
      ExpectFinderAt(s, 0, s.modules - 7);
      const std::vector<DecodedQr> decoded = DecodeQrCodes(RasterizeQrSymbol(s, 4, kQuietZoneModules));
      ASSERT_EQ(decoded.size(), 1u);
      EXPECT_EQ(decoded[0].text, payload);
      EXPECT_EQ(decoded[0].ec_level, QrEcLevelName(level));
    }
  }
}

TEST(QrSymbolTest, APayloadThatNeedsALargerVersionNamesPayloadSpecAndTheVersionItNeeds) {
  EXPECT_NO_THROW(EncodeQrSymbol(std::string(10, 'A'), QrSpec{1, QrEcLevel::kH}));
  try {
    EncodeQrSymbol(std::string(11, 'A'), QrSpec{1, QrEcLevel::kH});
    FAIL() << "11 alphanumeric characters fit version 1-H";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("AAAAAAAAAAA"), std::string::npos) << message;
    EXPECT_NE(message.find("(11 characters)"), std::string::npos) << message;
    EXPECT_NE(message.find("version 1-H"), std::string::npos) << message;
    EXPECT_NE(message.find("needs version 2 at level H"), std::string::npos) << message;
  }
  // The same 11 characters fit version 1 at level L (25 alphanumeric).
  EXPECT_EQ(EncodeQrSymbol(std::string(11, 'A'), QrSpec{1, QrEcLevel::kL}).modules, 21);
  try {
    EncodeQrSymbol(std::string(3000, 'a'), QrSpec{40, QrEcLevel::kH});
    FAIL() << "3000 bytes fit version 40-H (1273)";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nor any larger version"), std::string::npos) << e.what();
  }
}

TEST(QrSymbolTest, VersionOutsideOneToFortyIsBadInputNamingIt) {
  for (int version : {0, -3, 41}) {
    try {
      EncodeQrSymbol("YS1:I:7", QrSpec{version, QrEcLevel::kH});
      FAIL() << version;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("QR version " + std::to_string(version) + " is outside 1-40"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(QrSymbolTest, EcLevelNamesRoundTrip) {
  for (QrEcLevel level : {QrEcLevel::kL, QrEcLevel::kM, QrEcLevel::kQ, QrEcLevel::kH}) {
    EXPECT_EQ(ParseQrEcLevel(QrEcLevelName(level)), level);
  }
  EXPECT_EQ(ParseQrEcLevel("q"), QrEcLevel::kQ);
  EXPECT_FALSE(ParseQrEcLevel("X").has_value());
  EXPECT_FALSE(ParseQrEcLevel("").has_value());
  EXPECT_FALSE(ParseQrEcLevel("HH").has_value());
}

}  // namespace
}  // namespace yardstick
