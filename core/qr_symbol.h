#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace yardstick {

// The paper's code: version 3, error correction H. Marker geometry, the renderer and the back
// half assume it unless a QrSpec says otherwise.
inline constexpr int kQrVersion = 3;
inline constexpr int kQrModules = 29;  // 17 + 4 * version
inline constexpr int kQuietZoneModules = 4;
inline constexpr int kQrModulesWithQuietZone = kQrModules + 2 * kQuietZoneModules;
inline constexpr int kQrMinVersion = 1;
inline constexpr int kQrMaxVersion = 40;

// ISO/IEC 18004's error-correction levels: about 7, 15, 25 and 30% of the codewords restorable.
enum class QrEcLevel { kL, kM, kQ, kH };

// "L", "M", "Q" or "H".
const char* QrEcLevelName(QrEcLevel level);
// The level named by one letter, upper or lower case; nothing for anything else.
std::optional<QrEcLevel> ParseQrEcLevel(std::string_view name);

// Which symbol a code is printed as.
struct QrSpec {
  int version = kQrVersion;  // 1-40
  QrEcLevel ec_level = QrEcLevel::kH;

  int modules() const { return 17 + 4 * version; }
  // "3-H".
  std::string Name() const;
  // Throws InputError naming the field when the version is outside 1-40.
  void Check() const;
  bool operator==(const QrSpec&) const = default;
};

// A QR symbol's module matrix, row-major from the top-left.
struct QrSymbol {
  std::string payload;
  QrSpec spec;
  int modules = kQrModules;
  std::vector<uint8_t> dark;  // 1 = dark module

  bool IsDark(int col, int row) const { return dark[static_cast<size_t>(row) * modules + col] != 0; }
};

// How many characters of QR's alphanumeric set (0-9, A-Z, space, $%*+-./:) `spec` holds: 35 at
// the paper's 3-H, 10 at 1-H, 4296 at 40-L.
int QrAlphanumericCapacity(const QrSpec& spec);

// Encodes at exactly `spec`'s version and level, or throws InputError naming the payload, its
// length and the spec: the version is never bumped, because the printed side and the marker
// geometry are chosen for the version's module count.
QrSymbol EncodeQrSymbol(const std::string& payload, const QrSpec& spec = {});

}  // namespace yardstick
