// shims_checks.hpp for xsimd::fma3<xsimd::avx2>; compiled with kdpack_isa_sources(avx2).
#include "shims_checks.hpp"

namespace kdpack::test {
std::vector<std::string> shim_failures_avx2() {
    return shim_failures<xsimd::fma3<xsimd::avx2>>();
}
} // namespace kdpack::test
