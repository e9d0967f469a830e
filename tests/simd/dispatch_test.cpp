// kernels<W>(isa) and kernels<W>(): the right table per ISA and width, clear
// errors for impossible requests, and KDPACK_ISA forcing a lower ISA.
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>

#include "kdpack/error.hpp"
#include "kdpack/kernels.hpp"

using namespace kdpack;

namespace {

template <class F>
std::optional<ErrorCode> error_of(F f) {
    try {
        f();
    } catch (const Error& e) {
        return e.code();
    }
    return std::nullopt;
}

// Sets KDPACK_ISA for the scope (unset when `value` is null) and restores it afterwards.
class ScopedIsaEnv {
  public:
    explicit ScopedIsaEnv(const char* value) {
        if (const char* old = std::getenv("KDPACK_ISA")) saved_ = old;
        if (value != nullptr)
            setenv("KDPACK_ISA", value, 1);
        else
            unsetenv("KDPACK_ISA");
    }
    ~ScopedIsaEnv() {
        if (saved_)
            setenv("KDPACK_ISA", saved_->c_str(), 1);
        else
            unsetenv("KDPACK_ISA");
    }

  private:
    std::optional<std::string> saved_;
};

} // namespace

TEST(Dispatch, ScalarTableExistsAtEveryWidth) {
    EXPECT_EQ(kernels<4>(Isa::scalar).isa, Isa::scalar);
    EXPECT_EQ(kernels<8>(Isa::scalar).isa, Isa::scalar);
    EXPECT_EQ(kernels<16>(Isa::scalar).isa, Isa::scalar);
}

// Every SIMD table is its ISA's own: tagged with it, and no entry is the scalar reference's.
template <int W>
void expect_simd_table(Isa isa) {
    const KernelTable<W>& k = kernels<W>(isa);
    const KernelTable<W>& scalar = kernels<W>(Isa::scalar);
    EXPECT_EQ(k.isa, isa);
    EXPECT_NE(k.intersect_packet_triangles, scalar.intersect_packet_triangles);
    EXPECT_NE(k.occluded_packet_blocks, scalar.occluded_packet_blocks);
    EXPECT_NE(k.intersect_ray_watertight_blocks, scalar.intersect_ray_watertight_blocks);
    EXPECT_NE(k.intersect_packet_sphere, scalar.intersect_packet_sphere);
    EXPECT_NE(k.intersect_packet_triangles, nullptr);
    EXPECT_NE(k.occluded_packet_watertight_blocks, nullptr);
}

TEST(Dispatch, SimdTablesAreTheirIsasOwn) {
    if (isa_supported(Isa::sse4)) expect_simd_table<4>(Isa::sse4);
    if (isa_supported(Isa::avx2)) expect_simd_table<8>(Isa::avx2);
    if (isa_supported(Isa::avx512)) expect_simd_table<16>(Isa::avx512);
}

TEST(Dispatch, WrongWidthOrUnsupportedIsaIsAClearError) {
    for (Isa isa : {Isa::sse4, Isa::avx2, Isa::avx512}) {
        const ErrorCode expected =
            isa_supported(isa) ? ErrorCode::invalid_argument : ErrorCode::unsupported_isa;
        if (isa != Isa::sse4) {
            EXPECT_EQ(error_of([&] { kernels<4>(isa); }), expected);
        }
        if (isa != Isa::avx2) {
            EXPECT_EQ(error_of([&] { kernels<8>(isa); }), expected);
        }
        if (isa != Isa::avx512) {
            EXPECT_EQ(error_of([&] { kernels<16>(isa); }), expected);
        }
    }
    if (!isa_supported(Isa::avx512)) {
        EXPECT_EQ(error_of([] { kernels<16>(Isa::avx512); }), ErrorCode::unsupported_isa);
    }
}

TEST(Dispatch, DefaultIsTheWidestAllowedByTheMachine) {
    const ScopedIsaEnv env(nullptr);
    EXPECT_EQ(kernels<4>().isa, isa_supported(Isa::sse4) ? Isa::sse4 : Isa::scalar);
    EXPECT_EQ(kernels<8>().isa, isa_supported(Isa::avx2) ? Isa::avx2 : Isa::scalar);
    EXPECT_EQ(kernels<16>().isa, isa_supported(Isa::avx512) ? Isa::avx512 : Isa::scalar);
}

TEST(Dispatch, KdpackIsaForcesALowerIsa) {
    {
        const ScopedIsaEnv env("scalar");
        EXPECT_EQ(kernels<4>().isa, Isa::scalar);
        EXPECT_EQ(kernels<8>().isa, Isa::scalar);
        EXPECT_EQ(kernels<16>().isa, Isa::scalar);
    }
    if (isa_supported(Isa::sse4)) {
        const ScopedIsaEnv env("sse4");
        EXPECT_EQ(kernels<4>().isa, Isa::sse4);
        EXPECT_EQ(kernels<8>().isa, Isa::scalar);
        EXPECT_EQ(kernels<16>().isa, Isa::scalar);
    }
    if (isa_supported(Isa::avx512)) {
        const ScopedIsaEnv env("avx512");
        EXPECT_EQ(kernels<4>().isa, Isa::sse4); // a narrower packet still gets SIMD
        EXPECT_EQ(kernels<8>().isa, Isa::avx2);
        EXPECT_EQ(kernels<16>().isa, Isa::avx512);
    }
    const ScopedIsaEnv bogus("avx1024");
    EXPECT_EQ(error_of([] { kernels<8>(); }), ErrorCode::unsupported_isa);
}
