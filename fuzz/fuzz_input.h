#pragma once

// Shared by the fuzz targets (docs/design/reliability.md): the readers that take a path get the
// input through a scratch file, and InputError is the one answer to bad input they promise
// (exit 2). Any other exception escapes, so libFuzzer (or the replay driver) reports it.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"

namespace yardstick::fuzz {

// One file per process and target: libFuzzer's -jobs/-fork workers are separate processes.
inline std::filesystem::path ScratchFile(const uint8_t* data, size_t size, const std::string& name) {
  static const std::filesystem::path folder =
      std::filesystem::exists("/dev/shm") ? std::filesystem::path("/dev/shm") : std::filesystem::temp_directory_path();
  const std::filesystem::path path = folder / ("yardstick-fuzz-" + std::to_string(getpid()) + "-" + name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

template <typename Body>
void OnlyInputError(Body&& body) {
  try {
    body();
  } catch (const InputError&) {
  }
}

}  // namespace yardstick::fuzz
