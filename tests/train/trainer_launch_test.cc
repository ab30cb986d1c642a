// The trainer's launcher (train/trainer_launch.h): TrainOptions::Check names the bad field, and
// TrainerCommand builds the command line train.py parses.
#include "train/trainer_launch.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/option_error.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

class TrainerLaunchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("yardstick_trainer_launch_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "dataset" / "train" / "images");
    fs::create_directories(root_ / "dataset" / "train" / "masks");
  }
  void TearDown() override { fs::remove_all(root_); }

  TrainOptions Valid() const {
    TrainOptions options;
    options.dataset = (root_ / "dataset").string();
    options.out = (root_ / "model").string();
    return options;
  }
  fs::path root_;
};

// The field of the OptionError Check throws, "" when it passes; fails the test on any other throw.
std::string BadField(const TrainOptions& options) {
  try {
    options.Check();
  } catch (const OptionError& e) {
    return e.field();
  }
  return "";
}

TEST_F(TrainerLaunchTest, ValidOptionsPass) {
  EXPECT_NO_THROW(Valid().Check());
  TrainOptions steps = Valid();
  steps.steps = 5;
  EXPECT_NO_THROW(steps.Check());
}

TEST_F(TrainerLaunchTest, BadFieldsAreNamed) {
  TrainOptions o = Valid();
  o.steps = -1;
  EXPECT_EQ(BadField(o), "steps");
  o = Valid();
  o.epochs = 0;
  EXPECT_EQ(BadField(o), "epochs");
  o = Valid();
  o.arch = "x";
  EXPECT_EQ(BadField(o), "arch");
  o = Valid();
  o.arch = "unetpp";
  EXPECT_EQ(BadField(o), "");
  o = Valid();
  o.width = 0;
  EXPECT_EQ(BadField(o), "width");
  o = Valid();
  o.depth = 0;
  EXPECT_EQ(BadField(o), "depth");
  o = Valid();
  o.seed = -3;
  EXPECT_EQ(BadField(o), "seed");
  o = Valid();
  o.threads = 0;
  EXPECT_EQ(BadField(o), "threads");
  o = Valid();
  o.out.clear();
  EXPECT_EQ(BadField(o), "out");
}

TEST_F(TrainerLaunchTest, TheMessageSaysTheValue) {
  TrainOptions o = Valid();
  o.epochs = 0;
  try {
    o.Check();
    FAIL() << "expected an OptionError";
  } catch (const OptionError& e) {
    EXPECT_EQ(std::string(e.what()), "epochs = 0: must be at least 1");
  }
}

TEST_F(TrainerLaunchTest, TheDatasetIsRequiredUnlessExportingOnly) {
  TrainOptions o = Valid();
  o.dataset.clear();
  EXPECT_EQ(BadField(o), "dataset");
  o.export_only = true;
  EXPECT_NO_THROW(o.Check());
  // Exporting only never looks at the dataset, even a missing one.
  o.dataset = (root_ / "missing").string();
  EXPECT_NO_THROW(o.Check());
}

TEST_F(TrainerLaunchTest, ADatasetWithoutTrainImagesIsAnInputErrorNamingTheFolder) {
  fs::remove_all(root_ / "dataset" / "train" / "images");
  const TrainOptions o = Valid();
  try {
    o.Check();
    FAIL() << "expected an InputError";
  } catch (const OptionError& e) {
    FAIL() << "a dataset's content is input, not an option: " << e.what();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("--dataset"), std::string::npos) << message;
    EXPECT_NE(message.find((root_ / "dataset" / "train" / "images").string()), std::string::npos) << message;
  }
  fs::create_directories(root_ / "dataset" / "train" / "images");
  fs::remove_all(root_ / "dataset" / "train" / "masks");
  EXPECT_THROW(o.Check(), InputError);
}

TEST_F(TrainerLaunchTest, TrainerCommandDefaults) {
  TrainOptions o;
  o.dataset = "data";
  o.out = "models/m";
  EXPECT_EQ(TrainerCommand("/usr/bin/python3", "train/train.py", o),
            (std::vector<std::string>{"/usr/bin/python3", "train/train.py", "--out", "models/m", "--dataset", "data",
                                      "--arch", "unet", "--epochs", "20", "--width", "16", "--depth", "4", "--seed",
                                      "0", "--threads", "2"}));
}

TEST_F(TrainerLaunchTest, TrainerCommandEveryOption) {
  TrainOptions o;
  o.dataset = "data set";
  o.out = "m";
  o.arch = "unetpp";
  o.epochs = 3;
  o.steps = 40;
  o.width = 8;
  o.depth = 3;
  o.seed = 11;
  o.threads = 1;
  o.resume = true;
  o.extras = {"--crop", "128", "--lr", "0.001"};
  EXPECT_EQ(TrainerCommand("py", "t.py", o),
            (std::vector<std::string>{"py",     "t.py",     "--out",     "m",       "--dataset", "data set", "--arch",
                                      "unetpp", "--epochs", "3",         "--width", "8",         "--depth",  "3",
                                      "--seed", "11",       "--threads", "1",       "--steps",   "40",       "--resume",
                                      "--crop", "128",      "--lr",      "0.001"}));
}

TEST_F(TrainerLaunchTest, TrainerCommandExportOnlyWithoutDataset) {
  TrainOptions o;
  o.out = "m";
  o.export_only = true;
  const std::vector<std::string> argv = TrainerCommand("py", "t.py", o);
  EXPECT_EQ(std::find(argv.begin(), argv.end(), "--dataset"), argv.end());
  EXPECT_EQ(argv.back(), "--export-only");
  EXPECT_EQ(std::find(argv.begin(), argv.end(), "--steps"), argv.end());  // steps 0: epochs rule
}

// Every flag the launcher passes is one train.py declares (its argparse would exit otherwise).
TEST_F(TrainerLaunchTest, EveryFlagIsOneTrainPyDeclares) {
  std::ifstream in(fs::path(YARDSTICK_SOURCE_DIR) / "train" / "yardstick_train" / "train.py");
  ASSERT_TRUE(in) << "train/yardstick_train/train.py";
  const std::string source((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  TrainOptions o;
  o.dataset = "d";
  o.out = "m";
  o.steps = 1;
  o.resume = true;
  o.export_only = true;
  const std::vector<std::string> argv = TrainerCommand("py", "t.py", o);
  int flags = 0;
  for (const std::string& arg : argv) {
    if (arg.rfind("--", 0) != 0) continue;
    ++flags;
    EXPECT_NE(source.find("add_argument(\"" + arg + "\""), std::string::npos) << arg;
  }
  EXPECT_EQ(flags, 11);
}

}  // namespace
}  // namespace yardstick
