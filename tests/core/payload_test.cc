#include "core/payload.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace yardstick {
namespace {

TEST(PayloadTest, GroundRoundTrip) {
  for (const char* text :
       {"YS1:G:0:+0:+0:+0:0:200", "YS1:G:A7Z:-1250:+33:+5:359:9999", "YS1:G:ZZZZZZ:+9999:-9999:+0:90:1"}) {
    const PayloadParseResult parsed = ParsePayload(text);
    ASSERT_TRUE(parsed.payload.has_value()) << text << ": " << parsed.error;
    EXPECT_EQ(parsed.payload->kind, PayloadKind::kGround);
    EXPECT_EQ(FormatPayload(*parsed.payload), text);
  }
  const GroundPayload g = ParsePayload("YS1:G:A7Z:-1250:+33:+5:359:9999").payload->ground;
  EXPECT_EQ(g.id, "A7Z");
  EXPECT_EQ(g.x_mm, -1250);
  EXPECT_EQ(g.y_mm, 33);
  EXPECT_EQ(g.z_mm, 5);
  EXPECT_EQ(g.yaw_deg, 359);
  EXPECT_EQ(g.side_mm, 9999);
}

TEST(PayloadTest, InventoryRoundTrip) {
  for (const char* text : {"YS1:I:A", "YS1:I:SKU-0042 $%*+-./", "YS1:I:12345678901234567890123456789"}) {
    const PayloadParseResult parsed = ParsePayload(text);
    ASSERT_TRUE(parsed.payload.has_value()) << text << ": " << parsed.error;
    EXPECT_EQ(parsed.payload->kind, PayloadKind::kInventory);
    EXPECT_EQ(FormatPayload(*parsed.payload), text);
  }
}

struct Rejection {
  const char* text;
  const char* reason_fragment;
};

TEST(PayloadTest, RejectsMalformedWithReason) {
  const Rejection cases[] = {
      {"", "start"},
      {"hello", "alphanumeric"},
      {"YS2:I:ABC", "start"},
      {"YS1:X:ABC", "kind"},
      {"YS1:I:", "1-29"},
      {"YS1:I:123456789012345678901234567890", "more than the 35"},
      {"YS1:I:A:B", "':'"},
      {"YS1:I:abc", "alphanumeric"},
      {"YS1:G:0:+0:+0:+0:0", "8 fields"},
      {"YS1:G::+0:+0:+0:0:200", "id"},
      {"YS1:G:1234567:+0:+0:+0:0:200", "id"},
      {"YS1:G:0:0:+0:+0:0:200", "x must"},
      {"YS1:G:0:+0:+01:+0:0:200", "y must"},
      {"YS1:G:0:+0:+0:-0:0:200", "z must"},
      {"YS1:G:0:+0:+0:+0:360:200", "yaw"},
      {"YS1:G:0:+0:+0:+0:-1:200", "yaw"},
      {"YS1:G:0:+0:+0:+0:0:0", "side"},
      {"YS1:G:0:+0:+0:+0:0:10000", "side"},
      {"YS1:G:00000:+12345:+12345:+12345:0:200", "more than the 35"},
  };
  for (const Rejection& c : cases) {
    const PayloadParseResult parsed = ParsePayload(c.text);
    EXPECT_FALSE(parsed.payload.has_value()) << c.text;
    EXPECT_NE(parsed.error.find(c.reason_fragment), std::string::npos) << c.text << " -> " << parsed.error;
  }
}

TEST(PayloadTest, FormatRejectsOutOfSchema) {
  GroundPayload g;
  g.id = "0";
  g.yaw_deg = 400;
  EXPECT_THROW(FormatGroundPayload(g), InputError);
  g.yaw_deg = 0;
  g.id = "ab";
  EXPECT_THROW(FormatGroundPayload(g), InputError);
  g.id = "LONGID";
  g.x_mm = -999999;
  g.y_mm = -999999;
  EXPECT_THROW(FormatGroundPayload(g), InputError);  // 37 characters
  EXPECT_THROW(FormatInventoryPayload({"has:colon"}), InputError);
  EXPECT_THROW(FormatInventoryPayload({""}), InputError);
}

}  // namespace
}  // namespace yardstick
