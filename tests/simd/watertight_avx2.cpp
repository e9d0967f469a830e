// The watertight kernels for xsimd::fma3<xsimd::avx2>; compiled with kdpack_isa_sources(avx2).
#include "watertight_entry_points.hpp"

namespace kdpack::test {
const WatertightTable<8>& watertight_table_avx2() {
    return watertight::table<xsimd::fma3<xsimd::avx2>>();
}
} // namespace kdpack::test
