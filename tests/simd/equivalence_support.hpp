// Shared pieces of the SIMD-vs-scalar equivalence tests: which ISAs to run, bitwise float
// comparison, and random geometry at several scales.
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "kdpack/isa.hpp"
#include "kdpack/vec.hpp"

namespace kdpack::test {

inline constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// The SIMD ISAs this CPU/OS runs. The equivalence tests cover each, plus the scalar table.
inline std::vector<Isa> supported_simd_isas() {
    std::vector<Isa> out;
    for (Isa isa : {Isa::sse4, Isa::avx2, Isa::avx512})
        if (isa_supported(isa)) out.push_back(isa);
    return out;
}

/// Same bits (so -0 != +0 and NaN == NaN of the same payload): the tolerance of the
/// SIMD-vs-scalar comparison is zero (docs/numerics.md, "SIMD vs scalar tolerances").
inline bool same_bits(float a, float b) {
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

/// Scales of the random scenes: unit, huge (1e30), tiny (1e-30) and unit-sized geometry far
/// from the origin (where Wald's absolute terms lose the most precision).
struct Scale {
    const char* name;
    float size;   ///< extent of the geometry
    float offset; ///< distance of its centre from the origin
};
inline constexpr Scale kScales[] = {
    {"unit", 1.0f, 0.0f}, {"huge", 1e30f, 0.0f}, {"tiny", 1e-30f, 0.0f}, {"far", 1.0f, 1e5f}};

inline float uniform(std::mt19937& rng, float lo, float hi) {
    return std::uniform_real_distribution<float>(lo, hi)(rng);
}

/// A point in the scale's cube [offset - size, offset + size]^3.
inline Point3 random_point(std::mt19937& rng, const Scale& s, float extent = 1.0f) {
    auto c = [&] { return s.offset + s.size * uniform(rng, -extent, extent); };
    return {c(), c(), c()};
}

inline bool chance(std::mt19937& rng, double p) {
    return std::bernoulli_distribution(p)(rng);
}

inline int pick(std::mt19937& rng, int n) {
    return std::uniform_int_distribution<int>(0, n - 1)(rng);
}

/// A random lane mask of W lanes: often full, sometimes empty, else random bits.
inline std::uint32_t random_active(std::mt19937& rng, int w) {
    const std::uint32_t full = (1u << w) - 1u;
    if (chance(rng, 0.3)) return full;
    if (chance(rng, 0.05)) return 0;
    return std::uniform_int_distribution<std::uint32_t>(0, full)(rng);
}

} // namespace kdpack::test
