#include "core/qr_symbol.h"

#include <qrencode.h>

#include <array>
#include <memory>
#include <mutex>

#include "core/error.h"

namespace yardstick {

namespace {

QRecLevel ToQrencode(QrEcLevel level) {
  switch (level) {
    case QrEcLevel::kL:
      return QR_ECLEVEL_L;
    case QrEcLevel::kM:
      return QR_ECLEVEL_M;
    case QrEcLevel::kQ:
      return QR_ECLEVEL_Q;
    case QrEcLevel::kH:
      return QR_ECLEVEL_H;
  }
  return QR_ECLEVEL_H;
}

using QrCodePtr = std::unique_ptr<QRcode, decltype(&QRcode_free)>;

// QR_MODE_8 is only the hint for characters outside the alphanumeric set; libqrencode still
// picks alphanumeric mode for our payloads. Case-sensitive so lower case is never upcased.
// libqrencode takes the version as a minimum and bumps it when the text needs more.
QrCodePtr Encode(const std::string& text, const QrSpec& spec) {
  return QrCodePtr(QRcode_encodeString(text.c_str(), spec.version, ToQrencode(spec.ec_level), QR_MODE_8, 1),
                   &QRcode_free);
}

}  // namespace

const char* QrEcLevelName(QrEcLevel level) {
  switch (level) {
    case QrEcLevel::kL:
      return "L";
    case QrEcLevel::kM:
      return "M";
    case QrEcLevel::kQ:
      return "Q";
    case QrEcLevel::kH:
      return "H";
  }
  return "?";
}

std::optional<QrEcLevel> ParseQrEcLevel(std::string_view name) {
  for (QrEcLevel level : {QrEcLevel::kL, QrEcLevel::kM, QrEcLevel::kQ, QrEcLevel::kH}) {
    const char letter = QrEcLevelName(level)[0];
    if (name.size() == 1 && (name[0] == letter || name[0] == letter - 'A' + 'a')) return level;
  }
  return std::nullopt;
}

std::string QrSpec::Name() const { return std::to_string(version) + "-" + QrEcLevelName(ec_level); }

void QrSpec::Check() const {
  if (version < kQrMinVersion || version > kQrMaxVersion) {
    throw InputError("QR version " + std::to_string(version) + " is outside 1-40");
  }
}

int QrAlphanumericCapacity(const QrSpec& spec) {
  spec.Check();
  static std::mutex mutex;
  static std::array<int, 4 * kQrMaxVersion> known{};  // 0 = not yet measured
  const size_t slot = static_cast<size_t>(spec.version - 1) * 4 + static_cast<size_t>(spec.ec_level);
  std::lock_guard lock(mutex);
  if (known[slot] == 0) {
    // The longest run of 'A' libqrencode fits without bumping the version (at most 4296).
    const auto fits = [&](int length) {
      const QrCodePtr code = Encode(std::string(static_cast<size_t>(length), 'A'), spec);
      return code && code->version == spec.version;
    };
    int lo = 1, hi = 4297;  // fits(lo); !fits(hi)
    while (hi - lo > 1) {
      const int mid = (lo + hi) / 2;
      (fits(mid) ? lo : hi) = mid;
    }
    known[slot] = lo;
  }
  return known[slot];
}

QrSymbol EncodeQrSymbol(const std::string& payload, const QrSpec& spec) {
  spec.Check();
  if (payload.empty()) throw InputError("QR payload is empty");
  const QrCodePtr code = Encode(payload, spec);
  const std::string what =
      "QR payload '" + payload + "' (" + std::to_string(payload.size()) + " characters) does not fit version ";
  if (!code)
    throw InputError(what + spec.Name() + " (nor any larger version at level " + QrEcLevelName(spec.ec_level) + ")");
  if (code->version != spec.version || code->width != spec.modules()) {
    throw InputError(what + spec.Name() + " (it needs version " + std::to_string(code->version) + " at level " +
                     QrEcLevelName(spec.ec_level) + ")");
  }
  QrSymbol symbol;
  symbol.payload = payload;
  symbol.spec = spec;
  symbol.modules = code->width;
  symbol.dark.resize(static_cast<size_t>(code->width) * code->width);
  for (size_t i = 0; i < symbol.dark.size(); ++i) symbol.dark[i] = code->data[i] & 1;
  return symbol;
}

}  // namespace yardstick
