// shims_checks.hpp for xsimd::sse4_2; compiled with kdpack_isa_sources(sse4).
#include "shims_checks.hpp"

namespace kdpack::test {
std::vector<std::string> shim_failures_sse4() {
    return shim_failures<xsimd::sse4_2>();
}
} // namespace kdpack::test
