// Instruction counting of one piece of work: valgrind's callgrind counts only inside a
// region and dumps each region as its own profile, named, with per-function costs
// (benchmarks/callgrind_cases.py reads them). The program runs under
//   valgrind --tool=callgrind --collect-atstart=no ...
// so that nothing outside the regions is counted (set-up, scene builds, validation). Natively,
// and when valgrind's header is absent, a region just runs its work.
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define KDPACK_CALLGRIND_REGIONS 1
#else
#define KDPACK_CALLGRIND_REGIONS 0
#endif

namespace kdpack::cases {

/// Whether regions reach callgrind (the build found valgrind/callgrind.h).
inline constexpr bool kCallgrindRegions = KDPACK_CALLGRIND_REGIONS != 0;

/// Runs work() with callgrind's collection switched on, dumps the counts as the profile
/// "name" (which zeroes them for the next region), and prints the line
/// "case <name> units=<n> unit=<unit>": what the region's instructions are to be divided by.
template <class Work>
void count_case(const std::string& name, std::size_t units, const char* unit, Work&& work) {
#if KDPACK_CALLGRIND_REGIONS
    CALLGRIND_TOGGLE_COLLECT;
    work();
    CALLGRIND_TOGGLE_COLLECT;
    CALLGRIND_DUMP_STATS_AT(name.c_str());
#else
    work();
#endif
    std::printf("case %s units=%zu unit=%s\n", name.c_str(), units, unit);
}

} // namespace kdpack::cases
