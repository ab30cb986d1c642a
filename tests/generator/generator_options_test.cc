#include "generator/generator_options.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/option_error.h"

namespace yardstick {
namespace {

std::string CheckMessage(const GeneratorOptions& options) {
  try {
    options.Check();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(GeneratorOptionsTest, DefaultsAreValid) { EXPECT_EQ(CheckMessage(GeneratorOptions()), ""); }

// Check() names the field (the CLI turns it into the flag: tests/app/option_flags_test.cc).
std::string BadField(const GeneratorOptions& o) {
  try {
    o.Check();
  } catch (const OptionError& e) {
    return e.field();
  }
  return "";
}

TEST(GeneratorOptionsTest, BadFieldsAreNamed) {
  GeneratorOptions o;
  o.image_size = 10;
  EXPECT_EQ(BadField(o), "image_size");
  EXPECT_NE(CheckMessage(o).find("image_size = 10"), std::string::npos);
  o = GeneratorOptions();
  o.codes_min = 4;
  o.codes_max = 3;
  EXPECT_EQ(BadField(o), "codes_max");
  o = GeneratorOptions();
  o.occlusion_rate = 1.5;
  EXPECT_EQ(BadField(o), "occlusion_rate");
  o = GeneratorOptions();
  EXPECT_EQ(BadField(o), "");
}

TEST(GeneratorOptionsTest, ImageTooSmallForTheCodesIsRefused) {
  GeneratorOptions o;
  o.image_size = 200;
  o.codes_min = 5;
  o.codes_max = 5;
  EXPECT_NE(CheckMessage(o).find("too small"), std::string::npos);
  o.codes_min = o.codes_max = 1;
  EXPECT_EQ(CheckMessage(o), "");
}

TEST(GeneratorOptionsTest, VersionsTheImageCannotHoldAreRefusedNamingTheSpec) {
  GeneratorOptions o;
  o.specs = {};
  EXPECT_EQ(BadField(o), "specs");
  o.specs = {QrSpec{41, QrEcLevel::kH}};
  EXPECT_EQ(BadField(o), "specs");
  // 40-H at version 3's 2 px per module is 354 px, above 0.35 x 640 = 224 px.
  o.specs = {QrSpec{3, QrEcLevel::kH}, QrSpec{40, QrEcLevel::kH}};
  EXPECT_EQ(BadField(o), "specs");
  EXPECT_NE(CheckMessage(o).find("40-H"), std::string::npos) << CheckMessage(o);
  o.image_size = 1100;  // 385 px codes at most; two 40-H codes with quiet zones fit
  o.codes_max = 2;
  EXPECT_EQ(CheckMessage(o), "");
  EXPECT_DOUBLE_EQ(o.MinSidePx(QrSpec{10, QrEcLevel::kL}), 58.0 * 57 / 29);
}

TEST(GeneratorOptionsTest, SplitCountsAreFourOneOne) {
  EXPECT_EQ(SplitCountsFor(6000), (std::array<int, 3>{4000, 1000, 1000}));
  EXPECT_EQ(SplitCountsFor(200), (std::array<int, 3>{133, 33, 34}));
  EXPECT_EQ(SplitCountsFor(1), (std::array<int, 3>{1, 0, 0}));
  DatasetOptions d;
  d.out = "x";
  d.split_counts = {0, 0, 0};
  EXPECT_THROW(d.Check(), InputError);
}

}  // namespace
}  // namespace yardstick
