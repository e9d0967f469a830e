// Every shared benchmark mesh loads with the counts and bounds of ../shared/scenes/README.md.
// Each scene skips visibly when the file is absent (a fresh machine without ../shared).
#include <gtest/gtest.h>

#include "kdpack_tools/mesh_io.hpp"

namespace kdpack::tools {
namespace {

struct SharedScene {
    const char* file;
    std::size_t triangles;
    std::size_t vertices;
    Point3 lo, hi; // README bounds, rounded there to 3-4 significant digits
};

// From the table in ../shared/scenes/README.md.
const SharedScene kScenes[] = {
    {"bunny.ply.gz", 69451, 35947, {-0.0947f, 0.0330f, -0.0619f}, {0.0610f, 0.1873f, 0.0588f}},
    {"sponza-dabrovic.ply.gz", 66454, 39999, {-17.40f, -0.907f, -7.80f}, {17.42f, 15.65f, 7.80f}},
    {"sibenik.ply.gz", 75284, 40981, {-20.14f, -15.31f, -8.50f}, {20.14f, 15.30f, 8.50f}},
    {"conference.ply.gz", 331179, 194399, {-1020.1f, -2.79f, -1055.7f}, {1685.8f, 650.3f, 668.5f}},
    {"dragon.ply.gz", 871414, 437645, {-0.108f, 0.0527f, -0.0504f}, {0.0966f, 0.197f, 0.0412f}},
    {"dragon_res2.ply.gz",
     202520,
     100250,
     {-0.108f, 0.0527f, -0.0504f},
     {0.0966f, 0.197f, 0.0412f}},
    {"dragon_res3.ply.gz", 47794, 22998, {-0.108f, 0.0527f, -0.0504f}, {0.0966f, 0.197f, 0.0412f}},
    {"teapot.ply.gz", 6320, 3644, {-3.0f, 0.0f, -2.0f}, {3.434f, 3.15f, 2.0f}},
    {"cornell_box.ply.gz", 34, 76, {0, 0, 0}, {556.0f, 548.8f, 559.2f}},
};

class SharedScenes : public ::testing::TestWithParam<SharedScene> {};

TEST_P(SharedScenes, CountsAndBoundsMatchTheReadme) {
    const SharedScene& s = GetParam();
    const auto path = shared_scene(s.file);
    if (!path) GTEST_SKIP() << s.file << " not found in $KDPACK_SCENES_DIR or ../shared/scenes/ply";
    const Mesh mesh = load_mesh(*path);
    EXPECT_EQ(mesh.triangle_count(), s.triangles) << describe(mesh);
    EXPECT_EQ(mesh.vertex_count(), s.vertices) << describe(mesh);
    const Box3 b = mesh.bounds();
    const Vec3 d = s.hi - s.lo;
    // The dragons share one rounded box although each resolution differs slightly: allow 1 %
    // of the extent, far below any real difference between scenes.
    const float tol = 0.01f * std::max({d.x, d.y, d.z});
    for (int axis = 0; axis < 3; ++axis) {
        EXPECT_NEAR(b.lo[axis], s.lo[axis], tol) << s.file << " axis " << axis;
        EXPECT_NEAR(b.hi[axis], s.hi[axis], tol) << s.file << " axis " << axis;
    }
    for (const std::uint32_t i : mesh.indices)
        ASSERT_LT(i, mesh.vertex_count());
}

INSTANTIATE_TEST_SUITE_P(Readme, SharedScenes, ::testing::ValuesIn(kScenes), [](const auto& info) {
    std::string name = info.param.file;
    name = name.substr(0, name.find('.'));
    for (char& c : name)
        if (c == '-') c = '_';
    return name;
});

} // namespace
} // namespace kdpack::tools
