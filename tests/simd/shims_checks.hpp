// Checks of simd/shims.hpp for one arch, compiled into the TU generated per ISA from
// isa_checks.cpp.in with that ISA's flags. Returns a description of every failed check.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "simd/shims.hpp"

namespace kdpack::test {

template <class Arch>
std::vector<std::string> shim_failures_of() {
    using namespace kdpack::simd;
    using F = Floats<Arch>;
    constexpr int W = kWidthOf<Arch>;
    std::vector<std::string> failures;
    auto check = [&](bool ok, const std::string& what) {
        if (!ok) failures.push_back(what);
    };

    // Bitmask round trip for a spread of patterns, and lane order (bit i = lane i).
    const std::uint32_t full = first_lanes(W);
    for (std::uint32_t bits : {0u, 1u, 2u, 0x5u, 0xau, full, full >> 1, full & 0x9669u}) {
        const Mask<Arch> m = from_bitmask<Arch>(bits);
        check(to_bitmask(m) == (bits & full), "round trip of " + std::to_string(bits));
        alignas(64) float lane_values[W];
        xsimd::select(m, F(1.0f), F(0.0f)).store_aligned(lane_values);
        for (int i = 0; i < W; ++i)
            check((lane_values[i] == 1.0f) == (((bits >> i) & 1u) != 0),
                  "lane " + std::to_string(i) + " of " + std::to_string(bits));
    }
    check(to_bitmask(from_bitmask<Arch>(0xffffffffu)) == full, "high bits are ignored");

    alignas(64) float x[W];
    for (int i = 0; i < W; ++i)
        x[i] = static_cast<float>((i * 7) % W) - 3.0f; // a permutation of -3 .. W - 4
    const F v = F::load_aligned(x);
    const Mask<Arch> lower = v < F(0.0f);
    check(to_bitmask(lower) != 0, "some lanes are negative");

    // narrow and and_not.
    Mask<Arch> m = from_bitmask<Arch>(full);
    narrow(m, lower);
    check(to_bitmask(m) == to_bitmask(lower), "narrow");
    check(to_bitmask(and_not(from_bitmask<Arch>(full), lower)) == (full & ~to_bitmask(lower)),
          "and_not is m & ~c");

    // select_bits keeps every bit of the int32 lanes, including NaN-like patterns (-1).
    alignas(64) std::int32_t ids[W], picked[W];
    for (int i = 0; i < W; ++i)
        ids[i] = i % 3 == 0 ? -1 : 0x7fc00001 + i;
    select_bits(lower, Ints<Arch>::load_aligned(ids), Ints<Arch>(12345)).store_aligned(picked);
    for (int i = 0; i < W; ++i)
        check(picked[i] == (((to_bitmask(lower) >> i) & 1u) ? ids[i] : 12345),
              "select_bits lane " + std::to_string(i));

    // Horizontal min/max, ignoring NaN lanes.
    check(reduce_min(v) == -3.0f, "reduce_min");
    check(reduce_max(v) == static_cast<float>(W - 4), "reduce_max");
    x[1] = std::numeric_limits<float>::quiet_NaN();
    x[0] = -100.0f;
    check(reduce_min(F::load_aligned(x)) == -100.0f, "reduce_min with a NaN lane");

    // std_min/std_max keep std::min/std::max's NaN rule: the first argument on unordered.
    const float nan = std::numeric_limits<float>::quiet_NaN();
    alignas(64) float out[W];
    std_max(F(nan), F(1.0f)).store_aligned(out);
    check(std::isnan(out[0]), "std_max(NaN, 1) is NaN like std::max");
    std_max(F(1.0f), F(nan)).store_aligned(out);
    check(out[0] == 1.0f, "std_max(1, NaN) is 1 like std::max");
    std_min(F(nan), F(1.0f)).store_aligned(out);
    check(std::isnan(out[0]), "std_min(NaN, 1) is NaN like std::min");
    std_min(F(2.0f), F(1.0f)).store_aligned(out);
    check(out[0] == 1.0f, "std_min(2, 1)");
    std_min(F(0.0f), F(-0.0f)).store_aligned(out);
    check(!std::signbit(out[0]), "std_min(+0, -0) is +0 like std::min");
    return failures;
}

} // namespace kdpack::test
