#pragma once

#include <string>
#include <vector>

namespace yardstick {

// Runs argv[0] (a path, not looked up on PATH) with `argv` and waits; with `quiet` its stdout and
// stderr go to /dev/null. Returns the child's exit code, -1 if it did not exit normally, 127 if
// it could not be started. Throws std::runtime_error when fork or waitpid fail.
int RunProcess(const std::vector<std::string>& argv, bool quiet);

}  // namespace yardstick
