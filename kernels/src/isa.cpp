#include "kdpack/isa.hpp"

#include <cpuid.h>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "kdpack/error.hpp"
#include "simd/isa_traits.hpp"

namespace kdpack {
namespace {

struct CpuFeatures {
    bool sse42 = false, popcnt = false;
    bool avx2 = false, fma = false, bmi1 = false, bmi2 = false, f16c = false;
    bool avx512f = false, avx512dq = false, avx512bw = false, avx512vl = false, avx512cd = false;
    bool os_avx = false;    // XCR0: XMM and YMM state enabled
    bool os_avx512 = false; // XCR0: opmask and both ZMM halves enabled
};

std::uint64_t read_xcr0() {
    std::uint32_t eax = 0, edx = 0;
    // xgetbv with ecx = 0 reads XCR0; only valid when CPUID reports OSXSAVE.
    __asm__ volatile("xgetbv" : "=a"(eax), "=d"(edx) : "c"(0));
    return (std::uint64_t{edx} << 32) | eax;
}

CpuFeatures detect() {
    CpuFeatures f;
    unsigned a = 0, b = 0, c = 0, d = 0;
    if (!__get_cpuid(1, &a, &b, &c, &d)) return f;
    f.sse42 = c & bit_SSE4_2;
    f.popcnt = c & bit_POPCNT;
    f.fma = c & bit_FMA;
    f.f16c = c & bit_F16C;
    const bool osxsave = c & bit_OSXSAVE;
    if (osxsave) {
        const std::uint64_t xcr0 = read_xcr0();
        f.os_avx = (xcr0 & 0x6) == 0x6;
        f.os_avx512 = f.os_avx && (xcr0 & 0xe0) == 0xe0;
    }
    if (__get_cpuid_count(7, 0, &a, &b, &c, &d)) {
        f.bmi1 = b & bit_BMI;
        f.avx2 = b & bit_AVX2;
        f.bmi2 = b & bit_BMI2;
        f.avx512f = b & bit_AVX512F;
        f.avx512dq = b & bit_AVX512DQ;
        f.avx512cd = b & bit_AVX512CD;
        f.avx512bw = b & bit_AVX512BW;
        f.avx512vl = b & bit_AVX512VL;
    }
    return f;
}

const CpuFeatures& features() {
    static const CpuFeatures f = detect();
    return f;
}

bool is_isa(Isa isa) {
    const int value = static_cast<int>(isa);
    return value >= static_cast<int>(Isa::scalar) && value <= static_cast<int>(Isa::avx512);
}

/// "scalar, sse4, avx2, avx512", or only those this machine runs.
std::string isa_names(bool supported_only) {
    std::string names;
    for (Isa isa : kAllIsas) {
        if (supported_only && !isa_supported(isa)) continue;
        names += (names.empty() ? "" : ", ") + std::string(isa_name(isa));
    }
    return names;
}

} // namespace

std::string_view isa_name(Isa isa) noexcept {
    switch (isa) {
    case Isa::scalar:
        return "scalar";
    case Isa::sse4:
        return "sse4";
    case Isa::avx2:
        return "avx2";
    case Isa::avx512:
        return "avx512";
    }
    return "unknown";
}

std::optional<Isa> parse_isa(std::string_view name) noexcept {
    for (Isa isa : kAllIsas)
        if (isa_name(isa) == name) return isa;
    return std::nullopt;
}

int isa_width(Isa isa) noexcept {
    switch (isa) {
    case Isa::scalar:
        return 1;
    case Isa::sse4:
        return simd::IsaTraits<Isa::sse4>::kWidth;
    case Isa::avx2:
        return simd::IsaTraits<Isa::avx2>::kWidth;
    case Isa::avx512:
        return simd::IsaTraits<Isa::avx512>::kWidth;
    }
    return 1;
}

bool isa_supported(Isa isa) noexcept {
    const CpuFeatures& f = features();
    const bool sse4 = f.sse42 && f.popcnt;
    const bool avx2 = sse4 && f.os_avx && f.avx2 && f.fma && f.bmi1 && f.bmi2 && f.f16c;
    switch (isa) {
    case Isa::scalar:
        return true;
    case Isa::sse4:
        return sse4;
    case Isa::avx2:
        return avx2;
    case Isa::avx512:
        return avx2 && f.os_avx512 && f.avx512f && f.avx512dq && f.avx512bw && f.avx512vl &&
               f.avx512cd;
    }
    return false;
}

Isa best_isa() noexcept {
    for (Isa isa : {Isa::avx512, Isa::avx2, Isa::sse4})
        if (isa_supported(isa)) return isa;
    return Isa::scalar;
}

void require_isa(Isa isa) {
    // A value cast from an integer outside the enum is no ISA at all, not an unsupported one.
    if (!is_isa(isa))
        throw Error(ErrorCode::invalid_argument,
                    "ISA value " + std::to_string(static_cast<int>(isa)) + " (not a kdpack::Isa)");
    if (!isa_supported(isa))
        throw Error(ErrorCode::unsupported_isa, "ISA '" + std::string(isa_name(isa)) +
                                                    "' is not supported by this CPU/OS (it runs " +
                                                    isa_names(true) + ")");
}

Isa selected_isa() {
    const char* env = std::getenv("KDPACK_ISA");
    if (env == nullptr || *env == '\0') return best_isa();
    // The message names the variable: the caller may never have heard of it.
    const std::string setting = "KDPACK_ISA=" + std::string(env).substr(0, 64);
    const std::optional<Isa> isa = parse_isa(env);
    if (!isa)
        throw Error(ErrorCode::unsupported_isa,
                    setting + " is not an ISA; accepted values: " + isa_names(false) +
                        " (or unset: the best this machine runs)");
    if (!isa_supported(*isa))
        throw Error(ErrorCode::unsupported_isa, setting +
                                                    " names an ISA this CPU/OS cannot run; "
                                                    "accepted here: " +
                                                    isa_names(true));
    return *isa;
}

} // namespace kdpack
