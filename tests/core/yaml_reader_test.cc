#include "core/yaml_reader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <functional>
#include <string>

#include "core/error.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

// The message of the InputError that `f` throws ("" and a failure when it throws none).
std::string InputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

YAML::Node Doc(const std::string& text) { return LoadYamlText(text, "doc.yaml"); }

TEST(YamlReaderTest, SyntaxErrorsNameFileLineAndColumn) {
  const std::string message = InputErrorOf([] { Doc("a: 1\nb: [1, 2\n"); });
  EXPECT_NE(message.find("doc.yaml:"), std::string::npos) << message;
  EXPECT_NE(message.find("YAML syntax error"), std::string::npos) << message;
}

TEST(YamlReaderTest, LoadsAFileAndNamesOneThatCannotBeRead) {
  const fs::path path = fs::temp_directory_path() / ("yardstick_yaml_reader_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << "width: 7\n";
  EXPECT_EQ(LoadYamlFile(path)["width"].as<int>(), 7);
  fs::remove(path);
  const std::string message = InputErrorOf([&] { LoadYamlFile(path); });
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
}

TEST(YamlReaderTest, TypedGettersReadValuesAndFallBackWhenAbsentOrNull) {
  YamlMapReader top("doc.yaml", Doc("n: 2.5\ni: -3\nu: 18446744073709551615\nb: true\ns: text\nnothing:\n"), "");
  EXPECT_EQ(top.Double("n", 0.0), 2.5);
  EXPECT_EQ(top.Int("i", 0), -3);
  EXPECT_EQ(top.U64("u", 0), 18446744073709551615ull);
  EXPECT_TRUE(top.Bool("b", false));
  EXPECT_EQ(top.String("s", ""), "text");
  EXPECT_EQ(top.Double("nothing", 4.0), 4.0);
  EXPECT_EQ(top.Int("absent", 9), 9);
  EXPECT_NO_THROW(top.Finish());
}

TEST(YamlReaderTest, WrongTypesNameTheFieldPathLineAndValue) {
  YamlMapReader top("doc.yaml", Doc("name: x\ncamera:\n  width: wide\n"), "", "scene");
  YamlMapReader camera = top.Map("camera");
  const std::string message = InputErrorOf([&] { camera.Int("width", 1); });
  EXPECT_NE(message.find("doc.yaml:3:10: camera.width = 'wide': expected an integer"), std::string::npos) << message;
}

TEST(YamlReaderTest, RequiredFieldsNameTheDocumentOrTheMap) {
  YamlMapReader top("doc.yaml", Doc("camera:\n  width: 3\n"), "", "scene");
  std::string message = InputErrorOf([&] { top.Require("trajectory"); });
  EXPECT_NE(message.find("trajectory: missing field (required in 'scene')"), std::string::npos) << message;
  YamlMapReader camera = top.Map("camera");
  message = InputErrorOf([&] { camera.RequiredDouble("fx"); });
  EXPECT_NE(message.find("camera.fx: missing field (required in 'camera')"), std::string::npos) << message;
}

TEST(YamlReaderTest, FinishRejectsTheFirstUnknownKeyWhereItStands) {
  YamlMapReader top("doc.yaml", Doc("width: 3\nheigth: 4\n"), "camera");
  top.Int("width", 0);
  top.Int("height", 0);
  const std::string message = InputErrorOf([&] { top.Finish(); });
  EXPECT_NE(message.find("doc.yaml:2:1: camera.heigth: unknown key"), std::string::npos) << message;
}

TEST(YamlReaderTest, RangeChecksNameTheValue) {
  YamlMapReader top("doc.yaml", Doc("gain: -0.5\nexposure: -2\nseed: -1\nspan: [3, 1]\nsizes: [0, 2]\nbig: .inf\n"),
                    "sensor");
  EXPECT_NE(InputErrorOf([&] { top.Positive("gain", 1.0); }).find("sensor.gain = -0.5: must be positive"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] { top.NonNegative("exposure", 0.0); }).find("sensor.exposure = -2: must not be negative"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] { top.U64("seed", 0); }).find("sensor.seed = '-1': expected a non-negative integer"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] {
              top.Range("span", {0, 1});
            }).find("sensor.span = [3, 1]: expected [low, high]"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] {
              top.PositiveRange("sizes", {1, 2});
            }).find("sensor.sizes[0] = 0: must be positive"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] { top.Double("big", 0.0); }).find("sensor.big = '.inf': expected a finite number"),
            std::string::npos);
  // The fallback is checked like a value.
  EXPECT_NE(InputErrorOf([&] { top.Positive("absent", 0.0); }).find("must be positive"), std::string::npos);
}

TEST(YamlReaderTest, VectorsNameTheBadElement) {
  YamlMapReader top("doc.yaml", Doc("position: [1, 2, 3]\nshort: [1, 2]\nbad: [1, x, 3]\n"), "");
  EXPECT_EQ(top.RequiredVec<3>("position"), Eigen::Vector3d(1, 2, 3));
  EXPECT_NE(InputErrorOf([&] { top.RequiredVec<3>("short"); }).find("short = (a list): expected a list of 3 numbers"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] { top.RequiredVec<3>("bad"); }).find("bad[1] = 'x': expected a number"),
            std::string::npos);
}

TEST(YamlReaderTest, MatricesMustBeRigid) {
  YamlMapReader top("doc.yaml",
                    Doc("pose: [[0, -1, 0, 1], [1, 0, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]]\n"
                        "scaled: [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n"),
                    "");
  const Pose pose = top.Matrix(top.Require("pose"), "pose");
  EXPECT_EQ(pose.translation(), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(pose.linear()(1, 0), 1.0);
  EXPECT_NE(InputErrorOf([&] { top.Matrix(top.Require("scaled"), "scaled"); }).find("not a rigid transform"),
            std::string::npos);
}

TEST(YamlReaderTest, ScalarsTakeOneValueOrAListOfValues) {
  YamlMapReader top("doc.yaml", Doc("one: 4\nmany: [1, b, 3.5]\nempty: []\nnested: [1, [2]]\nmap: {a: 1}\n"), "grid");
  EXPECT_EQ(top.Scalars("one"), std::vector<std::string>{"4"});
  EXPECT_EQ(top.Scalars("many"), (std::vector<std::string>{"1", "b", "3.5"}));
  EXPECT_NE(InputErrorOf([&] { top.Scalars("empty"); }).find("grid.empty = []: expected at least one value"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] { top.Scalars("nested"); }).find("grid.nested[1] = (a list): expected a plain value"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] { top.Scalars("map"); }).find("expected a value or a list of values"), std::string::npos);
}

TEST(YamlReaderTest, EntriesKeepFileOrderAndCountAsKnown) {
  YamlMapReader top("doc.yaml", Doc("z.b: 1\na.c: [2]\nm: x\n"), "grid");
  const auto entries = top.Entries();
  ASSERT_EQ(entries.size(), 3u);
  EXPECT_EQ(entries[0].first, "z.b");
  EXPECT_EQ(entries[1].first, "a.c");
  EXPECT_TRUE(entries[1].second.IsSequence());
  EXPECT_EQ(entries[2].first, "m");
  EXPECT_NO_THROW(top.Finish());
}

TEST(YamlReaderTest, NonMapsAreRefusedWithTheDocumentName) {
  const YAML::Node scalar = Doc("3\n");
  const std::string message = InputErrorOf([&] { YamlMapReader("doc.yaml", scalar, "", "sweep"); });
  EXPECT_NE(message.find("sweep = '3': expected a map of fields"), std::string::npos) << message;
  YamlMapReader top("doc.yaml", Doc("codes: 5\n"), "");
  EXPECT_NE(InputErrorOf([&] { top.List("codes"); }).find("codes = '5': expected a list"), std::string::npos);
}

TEST(YamlReaderTest, NumbersInMessagesReadBack) {
  EXPECT_EQ(YamlNumberText(0.2), "0.2");
  EXPECT_EQ(YamlNumberText(-0.4), "-0.4");
  EXPECT_EQ(std::stod(YamlNumberText(0.1 + 0.2)), 0.1 + 0.2);
  EXPECT_EQ(IndexedField("objects", 2), "objects[2]");
}

}  // namespace
}  // namespace yardstick
