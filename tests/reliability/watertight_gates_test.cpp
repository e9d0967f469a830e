// Watertightness gates 1-3 (watertight_gates.hpp) on icospheres of 20 to 20480 triangles and
// a needle fan of 2000 slivers. The 1.3M-triangle icosphere is watertight_gates_slow_test.
#include "watertight_gates.hpp"

using namespace kdpack;
using namespace kdpack::test;

TEST(WatertightGates, Icospheres) {
    for (int levels : {0, 1, 3, 5})
        run_gates(icosphere(levels), inside_icosphere, levels == 5 ? 500 : 2000,
                  levels == 5 ? 500 : 2000);
}

// A needle fan inside its own bounds; `inside` keeps a margin of 20% of the local radius.
template <class Run>
void with_needle_fan(std::uint32_t blades, float radius, float half_length, Run run) {
    const auto inside = [=](std::mt19937& rng) {
        std::uniform_real_distribution<float> u(-1.0f, 1.0f);
        const float z = 0.5f * half_length * u(rng);
        const float r = 0.8f * radius * (1.0f - std::fabs(z) / half_length) * std::fabs(u(rng));
        const float angle = 3.14159265f * u(rng);
        return Point3{r * std::cos(angle), r * std::sin(angle), z};
    };
    run(needle_fan(blades, radius, half_length), inside);
}

TEST(WatertightGates, NeedleFan) {
    // 2000 slivers of aspect ratio ~30000: below float resolution beyond an offset of 10^3.
    with_needle_fan(1000, 0.01f, 1.0f, [](const ClosedMesh& m, auto inside) {
        run_gates(m, inside, 2000, 2000, {0.0f, 1e3f});
    });
    // 500 slivers of aspect ratio ~8000, large enough to stay a closed fan at 10^6.
    with_needle_fan(250, 10.0f, 1000.0f,
                    [](const ClosedMesh& m, auto inside) { run_gates(m, inside, 2000, 2000); });
}
