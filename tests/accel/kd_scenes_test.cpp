// The kd-tree on the shared real meshes ($KDPACK_SCENES_DIR/*.ply.gz): structure, sampled
// coverage, and brute-force equivalence with 100k rays on the scenes up to ~100k triangles
// and 2k rays on the larger ones. A missing mesh is a visible skip; the procedural scenes of
// kd_traverse_test cover the same cases without them.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "kd_test_support.hpp"
#include "kd_tree_checks.hpp"
#include "kdpack_tools/mesh_io.hpp"

namespace kdpack {
namespace {

struct SceneCase {
    const char* file;
    std::size_t rays;
};

class KdScene : public ::testing::TestWithParam<SceneCase> {};

TEST_P(KdScene, MatchesBruteForce) {
    const SceneCase& scene = GetParam();
    const auto path = tools::shared_scene(scene.file);
    if (!path) GTEST_SKIP() << scene.file << " not found (set KDPACK_SCENES_DIR)";
    const tools::Mesh mesh = tools::load_mesh(*path);
    const KdTree tree = KdTree::build(mesh.view());
    const KdBuildReport& r = tree.report();
    std::printf("[ scene    ] %s: %zu triangles, build %.2f s, %zu nodes, %.2f refs/tri\n",
                mesh.name.c_str(), r.triangles.kept, r.build_seconds, r.nodes,
                r.references_per_triangle);

    test::check_structure(tree);
    test::expect_no_empty_inner_nodes(tree);
    test::expect_report_consistent(tree, r.triangles.kept);
    test::expect_point_coverage(mesh.view(), tree);

    const test::BruteForce reference(mesh.view());
    const std::vector<Ray> rays = test::random_rays(tree.bounds(), scene.rays, 99);
    const std::size_t hits = test::expect_matches_brute_force(tree, reference, rays, mesh.name);
    EXPECT_GT(hits, scene.rays / 20);
}

INSTANTIATE_TEST_SUITE_P(
    Shared, KdScene,
    ::testing::Values(SceneCase{"cornell_box.ply.gz", 100000}, SceneCase{"teapot.ply.gz", 100000},
                      SceneCase{"dragon_res3.ply.gz", 100000},
                      SceneCase{"sponza-dabrovic.ply.gz", 100000},
                      SceneCase{"bunny.ply.gz", 100000}, SceneCase{"sibenik.ply.gz", 100000},
                      SceneCase{"dragon_res2.ply.gz", 2000}, SceneCase{"conference.ply.gz", 2000},
                      SceneCase{"dragon.ply.gz", 2000}),
    [](const ::testing::TestParamInfo<SceneCase>& info) {
        std::string name = info.param.file;
        name = name.substr(0, name.find('.'));
        for (char& c : name)
            if (c == '-') c = '_';
        return name;
    });

} // namespace
} // namespace kdpack
