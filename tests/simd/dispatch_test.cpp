// simd::kernels<W>(isa) and simd::kernels<W>(): the right table per ISA and width, clear
// errors for impossible requests, and KDPACK_ISA forcing a lower ISA.
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>

#include "kdpack/error.hpp"
#include "kdpack/simd/kernels.hpp"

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
    EXPECT_EQ(simd::kernels<4>(Isa::scalar).isa, Isa::scalar);
    EXPECT_EQ(simd::kernels<8>(Isa::scalar).isa, Isa::scalar);
    EXPECT_EQ(simd::kernels<16>(Isa::scalar).isa, Isa::scalar);
}

TEST(Dispatch, SimdTablesPointAtTheNamedEntryPoints) {
    if (isa_supported(Isa::sse4)) {
        const auto& k = simd::kernels<4>(Isa::sse4);
        EXPECT_EQ(k.isa, Isa::sse4);
        EXPECT_EQ(k.intersect_packet_triangles, &simd::sse4::intersect_packet_triangles);
        EXPECT_EQ(k.intersect_packet_sphere, &simd::sse4::intersect_packet_sphere);
    }
    if (isa_supported(Isa::avx2)) {
        const auto& k = simd::kernels<8>(Isa::avx2);
        EXPECT_EQ(k.isa, Isa::avx2);
        EXPECT_EQ(k.intersect_ray_blocks, &simd::avx2::intersect_ray_blocks);
        EXPECT_EQ(k.occluded_packet_blocks, &simd::avx2::occluded_packet_blocks);
    }
    if (isa_supported(Isa::avx512)) {
        const auto& k = simd::kernels<16>(Isa::avx512);
        EXPECT_EQ(k.isa, Isa::avx512);
        EXPECT_EQ(k.intersect_packet_blocks, &simd::avx512::intersect_packet_blocks);
        EXPECT_EQ(k.intersect_packet_box, &simd::avx512::intersect_packet_box);
    }
}

TEST(Dispatch, WrongWidthOrUnsupportedIsaIsAClearError) {
    for (Isa isa : {Isa::sse4, Isa::avx2, Isa::avx512}) {
        const ErrorCode expected =
            isa_supported(isa) ? ErrorCode::invalid_argument : ErrorCode::unsupported_isa;
        if (isa != Isa::sse4) {
            EXPECT_EQ(error_of([&] { simd::kernels<4>(isa); }), expected);
        }
        if (isa != Isa::avx2) {
            EXPECT_EQ(error_of([&] { simd::kernels<8>(isa); }), expected);
        }
        if (isa != Isa::avx512) {
            EXPECT_EQ(error_of([&] { simd::kernels<16>(isa); }), expected);
        }
    }
    if (!isa_supported(Isa::avx512)) {
        EXPECT_EQ(error_of([] { simd::kernels<16>(Isa::avx512); }), ErrorCode::unsupported_isa);
    }
}

TEST(Dispatch, DefaultIsTheWidestAllowedByTheMachine) {
    const ScopedIsaEnv env(nullptr);
    EXPECT_EQ(simd::kernels<4>().isa, isa_supported(Isa::sse4) ? Isa::sse4 : Isa::scalar);
    EXPECT_EQ(simd::kernels<8>().isa, isa_supported(Isa::avx2) ? Isa::avx2 : Isa::scalar);
    EXPECT_EQ(simd::kernels<16>().isa, isa_supported(Isa::avx512) ? Isa::avx512 : Isa::scalar);
}

TEST(Dispatch, KdpackIsaForcesALowerIsa) {
    {
        const ScopedIsaEnv env("scalar");
        EXPECT_EQ(simd::kernels<4>().isa, Isa::scalar);
        EXPECT_EQ(simd::kernels<8>().isa, Isa::scalar);
        EXPECT_EQ(simd::kernels<16>().isa, Isa::scalar);
    }
    if (isa_supported(Isa::sse4)) {
        const ScopedIsaEnv env("sse4");
        EXPECT_EQ(simd::kernels<4>().isa, Isa::sse4);
        EXPECT_EQ(simd::kernels<8>().isa, Isa::scalar);
        EXPECT_EQ(simd::kernels<16>().isa, Isa::scalar);
    }
    if (isa_supported(Isa::avx512)) {
        const ScopedIsaEnv env("avx512");
        EXPECT_EQ(simd::kernels<4>().isa, Isa::sse4); // a narrower packet still gets SIMD
        EXPECT_EQ(simd::kernels<8>().isa, Isa::avx2);
        EXPECT_EQ(simd::kernels<16>().isa, Isa::avx512);
    }
    const ScopedIsaEnv bogus("avx1024");
    EXPECT_EQ(error_of([] { simd::kernels<8>(); }), ErrorCode::unsupported_isa);
}
