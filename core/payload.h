#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace yardstick {

// Payload schema (docs/design/contract.md §3). Every payload fits version 3-H in alphanumeric mode.
inline constexpr int kMaxPayloadLength = 35;  // alphanumeric capacity of version 3-H
inline constexpr int kMaxItemLength = 29;
inline constexpr int kMaxGroundIdLength = 6;
inline constexpr int64_t kMaxAbsCoordinateMm = 9'999'999;

// `YS1:G:<id>:<x>:<y>:<z>:<yaw>:<side>`: a ground code and its world pose.
struct GroundPayload {
  std::string id;  // 1-6 of 0-9A-Z
  int64_t x_mm = 0;
  int64_t y_mm = 0;
  int64_t z_mm = 0;
  int yaw_deg = 0;    // 0-359, counter-clockwise from world +x
  int side_mm = 200;  // 1-9999, the symbol (of any version) without quiet zone
};

// `YS1:I:<item>`: an inventory code; the item is 1-29 alphanumeric characters without ':'.
struct InventoryPayload {
  std::string item;
};

enum class PayloadKind { kGround, kInventory };

struct Payload {
  PayloadKind kind = PayloadKind::kInventory;
  GroundPayload ground;        // valid when kind == kGround
  InventoryPayload inventory;  // valid when kind == kInventory
};

struct PayloadParseResult {
  std::optional<Payload> payload;
  std::string error;  // why it was rejected, when payload is empty
};

// A character of the QR alphanumeric set `0-9 A-Z space $ % * + - . / :`.
bool IsQrAlphanumeric(char c);

// Payloads are untrusted input from the world: parsing never throws and accepts only the
// canonical form, so Format(Parse(s)) == s.
PayloadParseResult ParsePayload(std::string_view text);

// Throw InputError naming the offending field when the payload is outside the schema.
std::string FormatGroundPayload(const GroundPayload& ground);
std::string FormatInventoryPayload(const InventoryPayload& inventory);
std::string FormatPayload(const Payload& payload);

}  // namespace yardstick
