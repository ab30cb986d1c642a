#pragma once

// Library options name their fields (OptionError, core/option_error.h); the CLI says the flag the
// user typed. One table for every subcommand, tested against each subcommand's --help.

#include <optional>
#include <string>
#include <string_view>

namespace yardstick {

struct FieldFlag {
  const char* command;  // "generate", "eval ablation", ...
  const char* field;    // the options struct's field, as OptionError names it
  const char* flag;     // what the user typed
};
const FieldFlag* FieldFlagsBegin();  // the table, for its test
const FieldFlag* FieldFlagsEnd();

// The flag of `field` in `command`, if the command has one.
std::optional<std::string> FlagOfField(std::string_view command, std::string_view field);

}  // namespace yardstick
