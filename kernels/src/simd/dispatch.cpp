#include <string>

#include "kdpack/error.hpp"
#include "kdpack/simd/kernels.hpp"
#include "scalar_kernels.hpp"

namespace kdpack::simd {
namespace {

// The one SIMD ISA with W float lanes.
template <int W>
constexpr Isa isa_of_width() {
    if constexpr (W == 4) return Isa::sse4;
    if constexpr (W == 8) return Isa::avx2;
    if constexpr (W == 16) return Isa::avx512;
}

template <int W>
const Kernels<W>& simd_table() {
    if constexpr (W == 4) return sse4::kTable;
    if constexpr (W == 8) return avx2::kTable;
    if constexpr (W == 16) return avx512::kTable;
}

} // namespace

template <int W>
const Kernels<W>& kernels(Isa isa) {
    static_assert(W == 4 || W == 8 || W == 16, "kernels exist for widths 4, 8, 16");
    require_isa(isa);
    if (isa == Isa::scalar) return scalar::table<W>();
    if (isa != isa_of_width<W>())
        throw Error(ErrorCode::invalid_argument, "ISA '" + std::string(isa_name(isa)) + "' has " +
                                                     std::to_string(isa_width(isa)) +
                                                     " lanes, not " + std::to_string(W));
    return simd_table<W>();
}

template <int W>
const Kernels<W>& kernels() {
    const Isa selected = selected_isa();
    if (static_cast<int>(selected) >= static_cast<int>(isa_of_width<W>()))
        return kernels<W>(isa_of_width<W>());
    return scalar::table<W>();
}

template const Kernels<4>& kernels<4>(Isa);
template const Kernels<8>& kernels<8>(Isa);
template const Kernels<16>& kernels<16>(Isa);
template const Kernels<4>& kernels<4>();
template const Kernels<8>& kernels<8>();
template const Kernels<16>& kernels<16>();

} // namespace kdpack::simd
