// The watertight kernels for xsimd::avx512bw; compiled with kdpack_isa_sources(avx512).
#include "watertight_entry_points.hpp"

namespace kdpack::test {
const WatertightTable<16>& watertight_table_avx512() {
    return watertight::table<xsimd::avx512bw>();
}
} // namespace kdpack::test
