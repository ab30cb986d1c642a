#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace yardstick {

inline constexpr int kQrVersion = 3;
inline constexpr int kQrModules = 29;  // 17 + 4 * version
inline constexpr int kQuietZoneModules = 4;
inline constexpr int kQrModulesWithQuietZone = kQrModules + 2 * kQuietZoneModules;

// A version 3, error correction H symbol: its 29 x 29 module matrix, row-major from the top-left.
struct QrSymbol {
  std::string payload;
  int modules = kQrModules;
  std::vector<uint8_t> dark;  // 1 = dark module

  bool IsDark(int col, int row) const { return dark[static_cast<size_t>(row) * modules + col] != 0; }
};

// Encodes at exactly version 3 level H, or throws InputError: the version is never bumped,
// because marker geometry (data zone, module pitch) assumes 29 modules.
QrSymbol EncodeQrSymbol(const std::string& payload);

}  // namespace yardstick
