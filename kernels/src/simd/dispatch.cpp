// kernels<W>(isa): the one place that turns an Isa into a kernel table (kdpack/kernels.hpp).
#include <string>

#include "kdpack/error.hpp"
#include "simd/isa_traits.hpp"
#include "simd/kernel_tables.hpp"

namespace kdpack {

template <int W>
const KernelTable<W>& kernels(Isa isa) {
    static_assert(W == 4 || W == 8 || W == 16, "kernels exist for widths 4, 8, 16");
    require_isa(isa);
    if (isa == Isa::scalar) return simd::scalar_kernel_table<W>();
    if (isa != simd::isa_of_width<W>())
        throw Error(ErrorCode::invalid_argument, "ISA '" + std::string(isa_name(isa)) + "' has " +
                                                     std::to_string(isa_width(isa)) +
                                                     " lanes, not " + std::to_string(W));
    return simd::simd_kernel_table<W>();
}

template <int W>
const KernelTable<W>& kernels() {
    constexpr Isa native = simd::isa_of_width<W>();
    if (static_cast<int>(selected_isa()) >= static_cast<int>(native)) return kernels<W>(native);
    return simd::scalar_kernel_table<W>();
}

template const KernelTable<4>& kernels<4>(Isa);
template const KernelTable<8>& kernels<8>(Isa);
template const KernelTable<16>& kernels<16>(Isa);
template const KernelTable<4>& kernels<4>();
template const KernelTable<8>& kernels<8>();
template const KernelTable<16>& kernels<16>();

} // namespace kdpack
