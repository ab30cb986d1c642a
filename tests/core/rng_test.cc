#include "core/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

namespace yardstick {
namespace {

TEST(RngTest, SameSeedSameStream) {
  Rng a = MakeItemRng(7, "train", 3);
  Rng b = MakeItemRng(7, "train", 3);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.NextU64(), b.NextU64());
}

TEST(RngTest, StreamsAndIndicesDiffer) {
  std::set<uint64_t> firsts;
  for (const char* stream : {"train", "val", "test"}) {
    for (uint64_t index = 0; index < 100; ++index) firsts.insert(MakeItemRng(7, stream, index).NextU64());
  }
  firsts.insert(MakeItemRng(8, "train", 0).NextU64());
  EXPECT_EQ(firsts.size(), 301u);
}

TEST(RngTest, UniformIntCoversInclusiveRange) {
  Rng rng(1);
  std::set<int64_t> seen;
  for (int i = 0; i < 2000; ++i) {
    const int64_t v = rng.UniformInt(-2, 3);
    ASSERT_GE(v, -2);
    ASSERT_LE(v, 3);
    seen.insert(v);
  }
  EXPECT_EQ(seen.size(), 6u);
  EXPECT_EQ(rng.UniformInt(5, 5), 5);
}

TEST(RngTest, DistributionMoments) {
  Rng rng(42);
  constexpr int kN = 200000;
  double sum = 0, sum2 = 0, usum = 0;
  for (int i = 0; i < kN; ++i) {
    const double z = rng.Normal(1.0, 2.0);
    sum += z;
    sum2 += z * z;
    const double u = rng.Uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    usum += u;
  }
  const double mean = sum / kN;
  const double sd = std::sqrt(sum2 / kN - mean * mean);
  EXPECT_NEAR(mean, 1.0, 0.03);
  EXPECT_NEAR(sd, 2.0, 0.03);
  EXPECT_NEAR(usum / kN, 0.5, 0.005);
}

// Golden values: the generator's outputs for fixed seeds are a contract (runs, training sets
// and sweeps are reproducible on any platform and standard library), so they are literals here,
// computed once; a change to core/rng.cc that moves any of them moves every rendered result.
TEST(RngTest, GoldenItemSeedsAndDraws) {
  EXPECT_EQ(ItemSeed(7, "train", 3), 0xAF6AF30276E36856ull);
  EXPECT_EQ(ItemSeed(0, "layout", 0), 0xDE1C15FE9225E9C0ull);
  Rng item = MakeItemRng(7, "train", 3);
  EXPECT_EQ(item.NextU64(), 0xFF4F54356000047Cull);
  EXPECT_EQ(item.NextU64(), 0xA1F42362EB4DD60Aull);
  EXPECT_EQ(item.NextU64(), 0xA426C5445C2FDC00ull);
  EXPECT_EQ(item.NextU64(), 0x78A4301D5E4A4A44ull);
  Rng frame = MakeItemRng(3, "frame", 12345);
  EXPECT_EQ(frame.NextU64(), 0x8E5698D268E8A8D6ull);
  EXPECT_EQ(frame.NextU64(), 0xD50F45FA3D1666C9ull);
  Rng plain(42);
  EXPECT_EQ(plain.NextU64(), 0x15780B2E0C2EC716ull);
  EXPECT_EQ(plain.NextU64(), 0x6104D9866D113A7Eull);
  EXPECT_EQ(plain.NextU64(), 0xAE17533239E499A1ull);
  EXPECT_EQ(plain.NextU64(), 0xECB8AD4703B360A1ull);
}

TEST(RngTest, GoldenDistributions) {
  Rng uniform(1);  // 53 random bits scaled by 2^-53: exact
  EXPECT_EQ(uniform.Uniform01(), 0x1.67e55eda1f8e2p-1);
  EXPECT_EQ(uniform.Uniform01(), 0x1.0a76ab2c8e6c9p-1);
  EXPECT_EQ(uniform.Uniform01(), 0x1.25f12eac10548p-1);
  Rng integer(1);
  std::vector<int64_t> draws;
  for (int i = 0; i < 6; ++i) draws.push_back(integer.UniformInt(-2, 3));
  EXPECT_EQ(draws, (std::vector<int64_t>{-1, 2, 0, 3, 3, 2}));
  Rng coin(5);
  EXPECT_EQ(std::vector<bool>({coin.Bernoulli(0.5), coin.Bernoulli(0.5), coin.Bernoulli(0.5), coin.Bernoulli(0.5)}),
            (std::vector<bool>{true, false, false, false}));
  // Box-Muller goes through std::log and std::cos, which a C library may round differently in
  // the last place: within 4 ulps.
  Rng normal(42);
  EXPECT_DOUBLE_EQ(normal.Normal(), -0x1.9cfc3b5554226p+0);
  EXPECT_DOUBLE_EQ(normal.Normal(), 0x1.9039f092211cbp-1);
  EXPECT_DOUBLE_EQ(normal.Normal(), 0x1.0409077faf56dp-6);
}

}  // namespace
}  // namespace yardstick
