// shims_checks.hpp for xsimd::avx512bw; compiled with kdpack_isa_sources(avx512).
#include "shims_checks.hpp"

namespace kdpack::test {
std::vector<std::string> shim_failures_avx512() {
    return shim_failures<xsimd::avx512bw>();
}
} // namespace kdpack::test
