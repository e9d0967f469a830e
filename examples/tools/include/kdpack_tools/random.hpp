// A small, fast, seeded random generator whose sequence is the same on every platform and
// standard library (std::uniform_real_distribution is not), so procedural scenes and ray
// workloads are reproducible bit for bit. SplitMix64 (Steele, Lea & Flood 2014).
#pragma once

#include <cstdint>

namespace kdpack::tools {

/// SplitMix64: passes BigCrush, one add and three multiply-xorshift steps per number.
class Rng {
  public:
    explicit constexpr Rng(std::uint64_t seed) : state_(seed) {}

    constexpr std::uint64_t next_u64() {
        std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    /// Uniform in [0, 1): the top 24 bits scaled by 2^-24, so every value is an exact float.
    constexpr float uniform() { return static_cast<float>(next_u64() >> 40) * 0x1.0p-24f; }
    /// Uniform in [lo, hi).
    constexpr float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }

  private:
    std::uint64_t state_;
};

} // namespace kdpack::tools
