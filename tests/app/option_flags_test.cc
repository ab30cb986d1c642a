// The CLI's table from options fields to flags (app/option_flags.h): every flag it names is one
// its subcommand really has, and a bad value reaches the user under the flag they typed.
#include "app/option_flags.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

#include "tests/support/cli_runner.h"

namespace yardstick {
namespace {

// "--codes-per-image (minimum)" -> "--codes-per-image".
std::string FlagName(const std::string& flag) { return flag.substr(0, flag.find(' ')); }

TEST(OptionFlagsTest, EveryFlagIsOneItsSubcommandHas) {
  std::map<std::string, std::string> help;  // per command, its --help text
  for (const FieldFlag* entry = FieldFlagsBegin(); entry != FieldFlagsEnd(); ++entry) {
    if (!help.count(entry->command)) {
      const CliResult result = RunYardstickOutput(std::string(entry->command) + " --help");
      ASSERT_EQ(result.exit_code, 0) << entry->command;
      help[entry->command] = result.output;
    }
    EXPECT_NE(help[entry->command].find(FlagName(entry->flag)), std::string::npos)
        << entry->command << " has no flag " << entry->flag << " (field " << entry->field << ")";
  }
}

TEST(OptionFlagsTest, LookupIsPerCommand) {
  EXPECT_EQ(FlagOfField("generate", "image_size").value_or(""), "--size");
  EXPECT_EQ(FlagOfField("eval segmentation", "min_side_px").value_or(""), "--min-side");
  EXPECT_FALSE(FlagOfField("estimate", "image_size").has_value());
}

TEST(OptionFlagsTest, BadValuesNameTheFlagNotTheField) {
  const CliResult size = RunYardstickOutput("generate --out /tmp/yardstick_option_flags_never --count 3 --size 10");
  EXPECT_EQ(size.exit_code, 2);
  EXPECT_NE(size.output.find("--size = 10"), std::string::npos) << size.output;
  EXPECT_EQ(size.output.find("image_size"), std::string::npos) << size.output;

  const CliResult min_side =
      RunYardstickOutput("generate --out /tmp/yardstick_option_flags_never --count 3 --min-side 5");
  EXPECT_EQ(min_side.exit_code, 2);
  EXPECT_NE(min_side.output.find("--min-side = 5"), std::string::npos) << min_side.output;
  EXPECT_EQ(min_side.output.find("min_side_px"), std::string::npos) << min_side.output;
}

}  // namespace
}  // namespace yardstick
