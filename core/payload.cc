#include "core/payload.h"

#include <charconv>
#include <cstring>
#include <vector>

#include "core/error.h"

namespace yardstick {
namespace {

bool IsDigitOrUpper(char c) { return (c >= '0' && c <= '9') || (c >= 'A' && c <= 'Z'); }

std::vector<std::string_view> SplitColons(std::string_view text) {
  std::vector<std::string_view> parts;
  size_t start = 0;
  while (true) {
    const size_t pos = text.find(':', start);
    if (pos == std::string_view::npos) {
      parts.push_back(text.substr(start));
      return parts;
    }
    parts.push_back(text.substr(start, pos - start));
    start = pos + 1;
  }
}

// Canonical unsigned decimal: no sign, no leading zeros (except "0"), at most max_digits.
bool ParseCanonicalUnsigned(std::string_view s, int max_digits, int64_t* value) {
  if (s.empty() || static_cast<int>(s.size()) > max_digits) return false;
  if (s.size() > 1 && s[0] == '0') return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return std::from_chars(s.data(), s.data() + s.size(), *value).ec == std::errc();
}

// Mandatory sign, then a canonical unsigned value; "-0" is not canonical.
bool ParseSignedMm(std::string_view s, int64_t* value) {
  if (s.size() < 2 || (s[0] != '+' && s[0] != '-')) return false;
  int64_t magnitude = 0;
  if (!ParseCanonicalUnsigned(s.substr(1), 7, &magnitude)) return false;
  if (s[0] == '-' && magnitude == 0) return false;
  *value = s[0] == '-' ? -magnitude : magnitude;
  return true;
}

std::string ValidateGroundId(std::string_view id) {
  if (id.empty() || id.size() > kMaxGroundIdLength) return "id must have 1-6 characters";
  for (char c : id) {
    if (!IsDigitOrUpper(c)) return "id may hold only 0-9 and A-Z";
  }
  return {};
}

std::string ValidateItem(std::string_view item) {
  if (item.empty() || item.size() > kMaxItemLength) return "item must have 1-29 characters";
  for (char c : item) {
    if (c == ':' || !IsQrAlphanumeric(c)) {
      return "item may hold only the QR alphanumeric set without ':'";
    }
  }
  return {};
}

std::string FormatSigned(int64_t v) { return (v < 0 ? "-" : "+") + std::to_string(v < 0 ? -v : v); }

PayloadParseResult Reject(std::string why) { return {std::nullopt, std::move(why)}; }

}  // namespace

bool IsQrAlphanumeric(char c) { return IsDigitOrUpper(c) || (c != '\0' && std::strchr(" $%*+-./:", c) != nullptr); }

PayloadParseResult ParsePayload(std::string_view text) {
  if (text.size() > kMaxPayloadLength) {
    return Reject("payload has " + std::to_string(text.size()) + " characters, more than the " +
                  std::to_string(kMaxPayloadLength) + " that fit version 3-H");
  }
  for (char c : text) {
    if (!IsQrAlphanumeric(c)) return Reject("payload holds a character outside the QR alphanumeric set");
  }
  const std::vector<std::string_view> parts = SplitColons(text);
  if (parts.size() < 3 || parts[0] != "YS1") return Reject("payload does not start with 'YS1:G:' or 'YS1:I:'");
  Payload payload;
  if (parts[1] == "I") {
    if (parts.size() != 3) return Reject("inventory payload: item must not contain ':'");
    if (std::string why = ValidateItem(parts[2]); !why.empty()) return Reject("inventory payload: " + why);
    payload.kind = PayloadKind::kInventory;
    payload.inventory.item = std::string(parts[2]);
    return {payload, {}};
  }
  if (parts[1] != "G") return Reject("payload kind must be 'G' (ground) or 'I' (inventory)");
  if (parts.size() != 8) {
    return Reject("ground payload needs 8 fields YS1:G:id:x:y:z:yaw:side, got " + std::to_string(parts.size()));
  }
  GroundPayload& g = payload.ground;
  payload.kind = PayloadKind::kGround;
  if (std::string why = ValidateGroundId(parts[2]); !why.empty()) return Reject("ground payload: " + why);
  g.id = std::string(parts[2]);
  const char* axis_names[3] = {"x", "y", "z"};
  int64_t* axes[3] = {&g.x_mm, &g.y_mm, &g.z_mm};
  for (int i = 0; i < 3; ++i) {
    if (!ParseSignedMm(parts[3 + i], axes[i])) {
      return Reject(std::string("ground payload: ") + axis_names[i] +
                    " must be signed integer millimetres like +0 or -1250, got '" + std::string(parts[3 + i]) + "'");
    }
  }
  int64_t yaw = 0;
  if (!ParseCanonicalUnsigned(parts[6], 3, &yaw) || yaw > 359) {
    return Reject("ground payload: yaw must be integer degrees 0-359, got '" + std::string(parts[6]) + "'");
  }
  int64_t side = 0;
  if (!ParseCanonicalUnsigned(parts[7], 4, &side) || side < 1) {
    return Reject("ground payload: side must be integer millimetres 1-9999, got '" + std::string(parts[7]) + "'");
  }
  g.yaw_deg = static_cast<int>(yaw);
  g.side_mm = static_cast<int>(side);
  return {payload, {}};
}

std::string FormatGroundPayload(const GroundPayload& g) {
  if (std::string why = ValidateGroundId(g.id); !why.empty()) {
    throw InputError("ground payload: " + why + ", got '" + g.id + "'");
  }
  const char* axis_names[3] = {"x", "y", "z"};
  const int64_t axes[3] = {g.x_mm, g.y_mm, g.z_mm};
  for (int i = 0; i < 3; ++i) {
    if (axes[i] < -kMaxAbsCoordinateMm || axes[i] > kMaxAbsCoordinateMm) {
      throw InputError(std::string("ground payload: ") + axis_names[i] + " = " + std::to_string(axes[i]) +
                       " mm is outside +-" + std::to_string(kMaxAbsCoordinateMm));
    }
  }
  if (g.yaw_deg < 0 || g.yaw_deg > 359) {
    throw InputError("ground payload: yaw = " + std::to_string(g.yaw_deg) + " is outside 0-359 degrees");
  }
  if (g.side_mm < 1 || g.side_mm > 9999) {
    throw InputError("ground payload: side = " + std::to_string(g.side_mm) + " is outside 1-9999 mm");
  }
  std::string text = "YS1:G:" + g.id + ":" + FormatSigned(g.x_mm) + ":" + FormatSigned(g.y_mm) + ":" +
                     FormatSigned(g.z_mm) + ":" + std::to_string(g.yaw_deg) + ":" + std::to_string(g.side_mm);
  if (text.size() > kMaxPayloadLength) {
    throw InputError("ground payload '" + text + "' has " + std::to_string(text.size()) +
                     " characters, more than the " + std::to_string(kMaxPayloadLength) + " that fit version 3-H");
  }
  return text;
}

std::string FormatInventoryPayload(const InventoryPayload& inventory) {
  if (std::string why = ValidateItem(inventory.item); !why.empty()) {
    throw InputError("inventory payload: " + why + ", got '" + inventory.item + "'");
  }
  return "YS1:I:" + inventory.item;
}

std::string FormatPayload(const Payload& payload) {
  return payload.kind == PayloadKind::kGround ? FormatGroundPayload(payload.ground)
                                              : FormatInventoryPayload(payload.inventory);
}

}  // namespace yardstick
