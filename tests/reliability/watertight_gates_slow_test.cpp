// Watertightness gates 1-3 on a 1,310,720-triangle icosphere (label "slow": brute force over
// a million triangles per ray for the projection and watertight counts).
#include "watertight_gates.hpp"

using namespace kdpack;
using namespace kdpack::test;

TEST(WatertightGatesSlow, MillionTriangleIcosphere) {
    run_gates(icosphere(8), inside_icosphere, 100, 100);
}
