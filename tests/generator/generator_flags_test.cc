// ParseCodesPerImage and ParseSplitCounts (generator/generator_options.h): `generate`'s
// --codes-per-image and --split, including numbers beyond int range.
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "generator/generator_options.h"

namespace yardstick {
namespace {

template <typename Parse>
std::string ErrorOf(Parse parse, const std::string& flag, const std::string& text) {
  try {
    parse(flag, text);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "'" << text << "' threw a non-InputError: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected an InputError for '" << text << "'";
  return "";
}

TEST(CodesPerImageTest, ValidForms) {
  EXPECT_EQ(ParseCodesPerImage("--codes-per-image", "3"), (std::pair<int, int>{3, 3}));
  EXPECT_EQ(ParseCodesPerImage("--codes-per-image", "2-5"), (std::pair<int, int>{2, 5}));
  EXPECT_EQ(ParseCodesPerImage("--codes-per-image", " 2 - 5 "), (std::pair<int, int>{2, 5}));
  EXPECT_EQ(ParseCodesPerImage("--codes-per-image", "10-30"), (std::pair<int, int>{10, 30}));
  // The parser reads the numbers; the range's sense is GeneratorOptions::Check's.
  EXPECT_EQ(ParseCodesPerImage("--codes-per-image", "5-2"), (std::pair<int, int>{5, 2}));
  EXPECT_EQ(ParseCodesPerImage("--codes-per-image", "2147483647"), (std::pair<int, int>{2147483647, 2147483647}));
}

TEST(CodesPerImageTest, MalformedIsAnInputErrorNamingTheFlag) {
  for (const std::string text : {"", "x", "2-", "-2", "2-5-7", "2,5", "2.5", "two"}) {
    const std::string message = ErrorOf(ParseCodesPerImage, "--codes-per-image", text);
    EXPECT_EQ(message.rfind("--codes-per-image = '" + text + "'", 0), 0u) << message;
    EXPECT_NE(message.find("MIN-MAX"), std::string::npos) << message;
  }
}

TEST(CodesPerImageTest, BeyondIntRangeIsAnInputErrorNotOutOfRange) {
  for (const std::string text : {"99999999999", "2-99999999999", "99999999999-3", "2147483648"}) {
    const std::string message = ErrorOf(ParseCodesPerImage, "--codes-per-image", text);
    EXPECT_NE(message.find("--codes-per-image"), std::string::npos) << message;
    EXPECT_NE(message.find(text), std::string::npos) << message;
  }
}

TEST(SplitCountsTest, ValidForms) {
  EXPECT_EQ(ParseSplitCounts("--split", "4000,1000,1000"), (std::array<int, 3>{4000, 1000, 1000}));
  EXPECT_EQ(ParseSplitCounts("--split", " 1 , 0 , 2 "), (std::array<int, 3>{1, 0, 2}));
  // Signs parse; DatasetOptions::Check refuses a negative count by its field.
  EXPECT_EQ(ParseSplitCounts("--split", "-1,2,3"), (std::array<int, 3>{-1, 2, 3}));
}

TEST(SplitCountsTest, MalformedIsAnInputErrorNamingTheFlag) {
  for (const std::string text : {"", "1,2", "1,2,3,4", "a,b,c", "1;2;3", "1,,3", "1.5,2,3"}) {
    const std::string message = ErrorOf(ParseSplitCounts, "--split", text);
    EXPECT_EQ(message.rfind("--split = '" + text + "'", 0), 0u) << message;
    EXPECT_NE(message.find("TRAIN,VAL,TEST"), std::string::npos) << message;
  }
}

TEST(SplitCountsTest, BeyondIntRangeIsAnInputErrorNotOutOfRange) {
  for (const std::string text : {"99999999999,1,1", "1,1,99999999999", "1,-99999999999,1"}) {
    const std::string message = ErrorOf(ParseSplitCounts, "--split", text);
    EXPECT_NE(message.find("--split"), std::string::npos) << message;
    EXPECT_NE(message.find(text), std::string::npos) << message;
  }
}

TEST(QrSpecsTest, EveryVersionAtEveryLevelInOrder) {
  EXPECT_EQ(ParseQrSpecs("--versions", "3", "--ec-levels", "H"), (std::vector<QrSpec>{QrSpec{}}));
  const std::vector<QrSpec> specs = ParseQrSpecs("--versions", "1-2, 6,2", "--ec-levels", "l, H");
  const std::vector<QrSpec> expected = {{1, QrEcLevel::kL}, {1, QrEcLevel::kH}, {2, QrEcLevel::kL},
                                        {2, QrEcLevel::kH}, {6, QrEcLevel::kL}, {6, QrEcLevel::kH}};
  EXPECT_EQ(specs, expected);
  EXPECT_EQ(ParseQrSpecs("--versions", "1-40", "--ec-levels", "L,M,Q,H").size(), 160u);
}

TEST(QrSpecsTest, MalformedOrOutOfRangeIsAnInputErrorNamingFlagAndValue) {
  const auto versions = [](const std::string& flag, const std::string& text) {
    ParseQrSpecs(flag, text, "--ec-levels", "H");
  };
  for (const std::string text : {"0", "41", "3-1", "x", "", "2,,4", "99999999999", "-3"}) {
    const std::string message = ErrorOf(versions, "--versions", text);
    EXPECT_NE(message.find("--versions = '" + text + "'"), std::string::npos) << message;
  }
  const auto levels = [](const std::string& flag, const std::string& text) {
    ParseQrSpecs("--versions", "3", flag, text);
  };
  for (const std::string text : {"X", "", "HH", "L,"}) {
    const std::string message = ErrorOf(levels, "--ec-levels", text);
    EXPECT_NE(message.find("--ec-levels = '" + text + "'"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace yardstick
