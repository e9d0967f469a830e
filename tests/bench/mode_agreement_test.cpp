// kdpack-bench's modes on a scene of two geometries. Every kdpack mode (and kernel variant)
// reports the geom_id Embree does when both engines get the geometries in the same order, and
// a swapped order (Embree's geomID 0 is kdpack's geom_id 1) fails the agreement check as
// geom_mismatch. Every -kernel mode answers exactly as the whole-call mode it is the variant
// of, and its timed runs leave the answers alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "agreement.hpp"
#include "embree_modes.hpp"
#include "kdpack/scene.hpp"
#include "kdpack_modes.hpp"
#include "kdpack_tools/embree_scene.hpp"
#include "trace_mode.hpp"

namespace kdpack::bench {
namespace {

/// A unit square in the plane z = 0 starting at x = x0: triangles 0 and 1, as in every square,
/// so that the two geometries' prim ids coincide and only geom_id tells them apart.
struct Square {
    std::vector<float> positions;
    std::vector<std::uint32_t> indices = {0, 1, 2, 0, 2, 3};
    explicit Square(float x0) : positions{x0, 0, 0, x0 + 1, 0, 0, x0 + 1, 1, 0, x0, 1, 0} {}
    MeshView view() const { return {positions, indices}; }
};

/// Rays down the z axis over both squares (x in [0, 3], the gap between them missed).
std::vector<Ray> rays_over_both() {
    std::vector<Ray> rays;
    for (int i = 0; i < 48; ++i)
        for (int j = 0; j < 16; ++j)
            rays.push_back(Ray::half_line(
                {(float(i) + 0.37f) / 16.0f, (float(j) + 0.61f) / 16.0f, 1}, {0, 0, -1}));
    return rays;
}

TraceResults run(const TraceMode& mode, const std::vector<Ray>& rays,
                 RunKind kind = RunKind::validated) {
    TraceResults results(rays.size());
    run_mode(mode, rays, results, 1, 64, kind);
    return results;
}

/// Both squares as geometries 0 and 1 of a kdpack scene and of an Embree scene (HIGH/ROBUST,
/// the bench's reference), and of an Embree scene that has them the other way round.
struct TwoSquares {
    Square left{0.0f}, right{2.0f};
    std::array<SceneGeometry, 2> in_order = {SceneGeometry{left.view()},
                                             SceneGeometry{right.view()}};
    std::array<SceneGeometry, 2> swapped = {in_order[1], in_order[0]};
    Scene kdpack{in_order};
    tools::EmbreeDevice device;
    tools::EmbreeScene embree{device, in_order, tools::EmbreeQuality::high,
                              tools::EmbreeFlags::robust};
    tools::EmbreeScene embree_swapped{device, swapped, tools::EmbreeQuality::high,
                                      tools::EmbreeFlags::robust};
    std::vector<Ray> rays = rays_over_both();
};

/// The kdpack modes and the kdpack and Embree kernel modes of width W on `prepared`.
template <int W>
void append_kernel_modes(const TwoSquares& s, bool closest_hit, const PreparedPackets<W>& prepared,
                         std::vector<TraceMode>& modes) {
    for (TraceMode& m : kdpack_kernel_modes<W>(s.kdpack, closest_hit, prepared))
        modes.push_back(std::move(m));
    modes.push_back(embree_kernel_mode<W>(s.embree, closest_hit, false, prepared));
}

TEST(ModeAgreement, EveryKdpackModeReportsEmbreesGeomIdAndASwapIsCaught) {
    const TwoSquares s;
    const std::vector<Ray>& rays = s.rays;
    const TraceResults reference = run(embree_single_mode(s.embree, true), rays);
    const TraceResults reference_swapped = run(embree_single_mode(s.embree_swapped, true), rays);

    std::size_t on_left = 0, on_right = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        on_left += reference.hit(i) && reference.geom[i] == 0 ? 1 : 0;
        on_right += reference.hit(i) && reference.geom[i] == 1 ? 1 : 0;
    }
    EXPECT_EQ(on_left, 256u);
    EXPECT_EQ(on_right, 256u);

    std::vector<TraceMode> modes = kdpack_modes(s.kdpack, true);
    const PreparedPackets<16> prepared(rays);
    for (TraceMode& m : kdpack_kernel_modes<16>(s.kdpack, true, prepared))
        modes.push_back(std::move(m));
    for (const TraceMode& mode : modes) {
        SCOPED_TRACE(mode.mode);
        const TraceResults answers = run(mode, rays);
        const Agreement same = compare(rays, reference, answers, true, {});
        EXPECT_EQ(same.geom_mismatch, 0u);
        EXPECT_EQ(same.hit_mismatch + same.prim_mismatch, 0u);
        EXPECT_TRUE(same.passes());
        const Agreement crossed = compare(rays, reference_swapped, answers, true, {});
        EXPECT_EQ(crossed.geom_mismatch, on_left + on_right); // no ray crosses a diagonal
        EXPECT_FALSE(crossed.passes());
    }
}

TEST(ModeAgreement, KernelModesAnswerAsTheirModesAndTheirTimedRunsWriteNothing) {
    const TwoSquares s;
    const std::vector<Ray>& rays = s.rays;
    for (const bool closest_hit : {true, false}) {
        SCOPED_TRACE(closest_hit ? "closest hit" : "occlusion");
        std::vector<TraceMode> calls = kdpack_modes(s.kdpack, closest_hit);
        for (TraceMode& m : embree_modes(s.embree, closest_hit, false))
            calls.push_back(std::move(m));
        const PreparedPackets<4> p4(rays);
        const PreparedPackets<8> p8(rays);
        const PreparedPackets<16> p16(rays);
        std::vector<TraceMode> kernels;
        append_kernel_modes<4>(s, closest_hit, p4, kernels);
        append_kernel_modes<8>(s, closest_hit, p8, kernels);
        append_kernel_modes<16>(s, closest_hit, p16, kernels);
        EXPECT_EQ(kernels.size(), 7u); // packet4/8/16, group16 and rtc*4/8/16
        for (const TraceMode& kernel : kernels) {
            SCOPED_TRACE(kernel.engine + "/" + kernel.mode);
            EXPECT_TRUE(kernel.kernel);
            const std::string name = kernel.mode.substr(0, kernel.mode.size() - 7);
            ASSERT_EQ(kernel.mode, name + "-kernel");
            const auto call = std::find_if(calls.begin(), calls.end(), [&](const TraceMode& m) {
                return m.engine == kernel.engine && m.mode == name;
            });
            ASSERT_NE(call, calls.end());
            EXPECT_FALSE(call->kernel);
            const TraceResults expected = run(*call, rays);
            const TraceResults answers = run(kernel, rays);
            EXPECT_EQ(answers.t, expected.t);
            EXPECT_EQ(answers.prim, expected.prim);
            EXPECT_EQ(answers.geom, expected.geom);
            EXPECT_GT(std::count(answers.prim.begin(), answers.prim.end(), kInvalidPrim), 0);
            EXPECT_LT(std::count(answers.prim.begin(), answers.prim.end(), kInvalidPrim),
                      static_cast<std::ptrdiff_t>(rays.size()));
            const TraceResults untouched = run(kernel, rays, RunKind::timed);
            EXPECT_EQ(std::count(untouched.prim.begin(), untouched.prim.end(), kInvalidPrim),
                      static_cast<std::ptrdiff_t>(rays.size()));
        }
    }
}

TEST(ModeAgreement, KernelModesRefuseAnotherRayBuffer) {
    const TwoSquares s;
    const PreparedPackets<8> prepared(s.rays);
    const std::vector<Ray> other(s.rays.begin(), s.rays.begin() + 100);
    for (const TraceMode& kernel : kdpack_kernel_modes<8>(s.kdpack, true, prepared))
        EXPECT_THROW(run(kernel, other), std::logic_error);
}

} // namespace
} // namespace kdpack::bench
