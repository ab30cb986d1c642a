#pragma once

#include <stdexcept>
#include <string>

namespace yardstick {

// Something the user must fix: an unreadable or malformed file, an impossible parameter.
// The CLI maps it to exit code 2; the message names the file, field and value.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Exit codes shared by every subcommand (docs/design/contract.md §2).
enum ExitCode : int {
  kExitOk = 0,
  kExitCheckFailed = 1,
  kExitBadInput = 2,
  kExitInternalError = 3,
};

}  // namespace yardstick
