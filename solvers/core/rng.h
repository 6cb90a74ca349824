// Counter-seeded random numbers: every pixel, sample or particle gets its own stream,
// derived from (base seed, indices) by hashing, never from a shared generator or the clock.
// The same indices give the same numbers whatever the thread count or scheduling.
//
// Generator: PCG32 (O'Neill 2014, "PCG: A Family of Simple Fast Space-Efficient
// Statistically Good Algorithms for Random Number Generation"), XSH-RR output.
// Seeding: SplitMix64 finaliser (Steele et al. 2014) over the index tuple.
#pragma once
#include <cstdint>
#include <initializer_list>

namespace lumiflow {

// SplitMix64's output function: a bijective 64-bit mixer.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Combines a base seed with a tuple of indices (pixel, sample, particle, ...).
constexpr std::uint64_t hash_indices(std::uint64_t seed, std::initializer_list<std::uint64_t> keys) {
  std::uint64_t h = mix64(seed);
  for (std::uint64_t k : keys) h = mix64(h ^ mix64(k + 0x632be59bd9b4e019ULL));
  return h;
}

class Rng {
 public:
  // A stream identified by a base seed and any number of indices.
  Rng(std::uint64_t seed, std::initializer_list<std::uint64_t> keys) {
    const std::uint64_t h = hash_indices(seed, keys);
    inc_ = (mix64(h ^ 0xda3e39cb94b95bdbULL) << 1u) | 1u;
    state_ = 0;
    next_u32();
    state_ += h;
    next_u32();
  }
  explicit Rng(std::uint64_t seed) : Rng(seed, {}) {}

  std::uint32_t next_u32() {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + inc_;
    const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<std::uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() {
    const std::uint64_t hi = next_u32() >> 5;  // 27 bits
    const std::uint64_t lo = next_u32() >> 6;  // 26 bits
    return static_cast<double>((hi << 26) | lo) * (1.0 / 9007199254740992.0);
  }
  // Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }

 private:
  std::uint64_t state_ = 0;
  std::uint64_t inc_ = 1;
};

}  // namespace lumiflow
