#pragma once

#include <cstdint>
#include <string_view>

namespace yardstick {

// xoshiro256** with our own distributions, so streams are identical across standard
// libraries (std::uniform_real_distribution and friends are implementation-defined).
class Rng {
 public:
  explicit Rng(uint64_t seed);

  uint64_t NextU64();
  // Uniform in [0, 1), 53 random bits.
  double Uniform01();
  double Uniform(double lo, double hi);
  // Uniform integer in [lo, hi], both inclusive.
  int64_t UniformInt(int64_t lo, int64_t hi);
  double Normal(double mean = 0.0, double stddev = 1.0);
  bool Bernoulli(double p);

 private:
  uint64_t state_[4];
};

// One generator per item, seeded from (seed, stream, index): the stream names what is being
// drawn (a split, the layout, a frame, a sweep trial), so results do not depend on the order
// or thread in which items are produced, and streams never share draws.
Rng MakeItemRng(uint64_t seed, std::string_view stream, uint64_t index);

// Stable 64-bit hash of (seed, stream, index), also usable to seed third-party RNGs.
uint64_t ItemSeed(uint64_t seed, std::string_view stream, uint64_t index);

}  // namespace yardstick
