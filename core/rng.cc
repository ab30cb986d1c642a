#include "core/rng.h"

#include <cmath>
#include <numbers>

namespace yardstick {
namespace {

uint64_t SplitMix64(uint64_t& x) {
  uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

uint64_t Fnv1a(std::string_view text) {
  uint64_t h = 0xCBF29CE484222325ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001B3ull;
  }
  return h;
}

}  // namespace

Rng::Rng(uint64_t seed) {
  uint64_t x = seed;
  for (uint64_t& s : state_) s = SplitMix64(x);
}

uint64_t Rng::NextU64() {
  const uint64_t result = Rotl(state_[1] * 5, 7) * 9;
  const uint64_t t = state_[1] << 17;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = Rotl(state_[3], 45);
  return result;
}

double Rng::Uniform01() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

double Rng::Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }

int64_t Rng::UniformInt(int64_t lo, int64_t hi) {
  if (hi <= lo) return lo;
  const uint64_t range = static_cast<uint64_t>(hi - lo) + 1;
  // Rejection sampling removes the modulo bias.
  const uint64_t limit = range == 0 ? 0 : (UINT64_MAX / range) * range;
  uint64_t draw;
  do {
    draw = NextU64();
  } while (limit != 0 && draw >= limit);
  return lo + static_cast<int64_t>(range == 0 ? draw : draw % range);
}

double Rng::Normal(double mean, double stddev) {
  // Box-Muller; one of the pair is dropped so the stream stays stateless between calls.
  double u1 = Uniform01();
  while (u1 <= 0.0) u1 = Uniform01();
  const double u2 = Uniform01();
  const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  return mean + stddev * z;
}

bool Rng::Bernoulli(double p) { return Uniform01() < p; }

uint64_t ItemSeed(uint64_t seed, std::string_view stream, uint64_t index) {
  uint64_t x = seed;
  uint64_t h = SplitMix64(x);
  x = h ^ Fnv1a(stream);
  h = SplitMix64(x);
  x = h ^ (index * 0xD1B54A32D192ED03ull);
  return SplitMix64(x);
}

Rng MakeItemRng(uint64_t seed, std::string_view stream, uint64_t index) { return Rng(ItemSeed(seed, stream, index)); }

}  // namespace yardstick
