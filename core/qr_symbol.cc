#include "core/qr_symbol.h"

#include <qrencode.h>

#include <memory>

#include "core/error.h"

namespace yardstick {

QrSymbol EncodeQrSymbol(const std::string& payload) {
  if (payload.empty()) throw InputError("QR payload is empty");
  // QR_MODE_8 is only the hint for characters outside the alphanumeric set; libqrencode still
  // picks alphanumeric mode for our payloads. Case-sensitive so lower case is never upcased.
  std::unique_ptr<QRcode, decltype(&QRcode_free)> code(
      QRcode_encodeString(payload.c_str(), kQrVersion, QR_ECLEVEL_H, QR_MODE_8, 1), &QRcode_free);
  if (!code) {
    throw InputError("QR payload '" + payload + "' cannot be encoded at version 3-H (" +
                     std::to_string(payload.size()) + " characters; at most 35 alphanumeric fit)");
  }
  if (code->version != kQrVersion || code->width != kQrModules) {
    throw InputError("QR payload '" + payload + "' does not fit version 3-H (it needs version " +
                     std::to_string(code->version) + "; at most 35 alphanumeric characters fit)");
  }
  QrSymbol symbol;
  symbol.payload = payload;
  symbol.modules = code->width;
  symbol.dark.resize(static_cast<size_t>(code->width) * code->width);
  for (size_t i = 0; i < symbol.dark.size(); ++i) symbol.dark[i] = code->data[i] & 1;
  return symbol;
}

}  // namespace yardstick
