#include "generator/payload_sampler.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/payload.h"
#include "core/qr_symbol.h"
#include "core/rng.h"

namespace fs = std::filesystem;

namespace yardstick {
namespace {

TEST(PayloadSamplerTest, PayloadsForSmallSymbolsAreShortInventoryItemsThatFit) {
  const QrSpec one_h{1, QrEcLevel::kH};
  ASSERT_EQ(QrAlphanumericCapacity(one_h), 10);
  Rng rng(5);
  for (int i = 0; i < 500; ++i) {
    const std::string payload = SampleTrainingPayload(rng, QrAlphanumericCapacity(one_h));
    ASSERT_LE(payload.size(), 10u) << payload;
    EXPECT_EQ(payload.rfind("YS1:I:", 0), 0u) << payload;
    EXPECT_TRUE(ParsePayload(payload).payload.has_value()) << payload << ": " << ParsePayload(payload).error;
    EXPECT_NO_THROW(EncodeQrSymbol(payload, one_h)) << payload;
  }
}

TEST(PayloadSamplerTest, CapacitiesAreTheStandardsAlphanumericOnes) {
  // ISO/IEC 18004 table 7: alphanumeric capacity.
  EXPECT_EQ(QrAlphanumericCapacity(QrSpec{3, QrEcLevel::kH}), kMaxPayloadLength);
  EXPECT_EQ(QrAlphanumericCapacity(QrSpec{1, QrEcLevel::kL}), 25);
  EXPECT_EQ(QrAlphanumericCapacity(QrSpec{2, QrEcLevel::kM}), 38);
  EXPECT_EQ(QrAlphanumericCapacity(QrSpec{10, QrEcLevel::kQ}), 221);
  EXPECT_EQ(QrAlphanumericCapacity(QrSpec{40, QrEcLevel::kL}), 4296);
}

TEST(PayloadSamplerTest, APayloadLineThatDoesNotFitOneOfTheSpecsNamesLineAndSpec) {
  const fs::path path = fs::temp_directory_path() / ("yardstick_payloads_" + std::to_string(::getpid()) + ".txt");
  std::ofstream(path) << "YS1:I:A\nYS1:I:PALLET 12\n";
  EXPECT_EQ(ReadPayloadFile(path).size(), 2u);
  try {
    ReadPayloadFile(path, {QrSpec{2, QrEcLevel::kH}, QrSpec{1, QrEcLevel::kH}});
    ADD_FAILURE() << "YS1:I:PALLET 12 fits 1-H";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("line 2"), std::string::npos) << message;
    EXPECT_NE(message.find("version 1-H"), std::string::npos) << message;
  }
  fs::remove(path);
}

}  // namespace
}  // namespace yardstick
