// simd/shims.hpp (bitmasks, narrowing, horizontal min/max, std::min/max NaN rule) on
// every ISA this machine runs.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "isa_checks.hpp"
#include "kdpack/isa.hpp"

using namespace kdpack;

TEST(Shims, EverySupportedIsa) {
    int tested = 0;
    for (Isa isa : {Isa::sse4, Isa::avx2, Isa::avx512}) {
        if (!isa_supported(isa)) continue;
        const std::vector<std::string> failures =
            isa == Isa::sse4   ? test::shim_failures<Isa::sse4>()
            : isa == Isa::avx2 ? test::shim_failures<Isa::avx2>()
                               : test::shim_failures<Isa::avx512>();
        for (const std::string& f : failures)
            ADD_FAILURE() << isa_name(isa) << ": " << f;
        ++tested;
    }
    ASSERT_GT(tested, 0) << "no SIMD ISA is supported here: the shims are untested";
}
