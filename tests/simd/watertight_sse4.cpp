// The watertight kernels for xsimd::sse4_2; compiled with kdpack_isa_sources(sse4).
#include "watertight_entry_points.hpp"

namespace kdpack::test {
const WatertightTable<4>& watertight_table_sse4() {
    return watertight::table<xsimd::sse4_2>();
}
} // namespace kdpack::test
