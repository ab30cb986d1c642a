#pragma once

// Runs the built `yardstick` binary as a user would, for the end-to-end tests.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace yardstick {

// Exit code of `yardstick ARGS` (output discarded), -1 if it did not exit normally.
inline int RunYardstick(const std::string& args) {
  const std::string command = std::string(YARDSTICK_BINARY) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The whole file as bytes, empty if it cannot be read.
inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace yardstick
