// kd-tree robustness: rays lying exactly in split planes, rays along leaf boundaries (the
// line where split planes of two axes meet) and triangles lying in split planes. The Scene
// (single rays and streams) must find exactly the closest hit that brute force over the same
// precomputed triangles finds: no hit may be lost to the traversal.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "kd_node.hpp"
#include "kdpack/scene.hpp"
#include "kdpack/triangle_accel.hpp"
#include "scene_queries.hpp"
#include "scene_state.hpp"

using namespace kdpack;
using namespace kdpack::test;

namespace {

// The faces of a 3 x 3 x 3 lattice of unit cubes (every triangle in an axis plane x, y or
// z = integer, where the SAH puts its splits) and a few random triangles across them.
Soup lattice() {
    Soup s;
    for (int axis = 0; axis < 3; ++axis)
        for (int plane = 0; plane <= 3; ++plane)
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) {
                    const auto p = [&](float u, float v) {
                        float c[3];
                        c[axis] = static_cast<float>(plane);
                        c[(axis + 1) % 3] = static_cast<float>(i) + u;
                        c[(axis + 2) % 3] = static_cast<float>(j) + v;
                        return Point3{c[0], c[1], c[2]};
                    };
                    s.add(p(0, 0), p(1, 0), p(1, 1));
                    s.add(p(0, 0), p(1, 1), p(0, 1));
                }
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 3.0f);
    for (int i = 0; i < 64; ++i)
        s.add({u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)});
    return s;
}

// The split planes (axis, position) of the scene's inner nodes.
std::vector<std::pair<int, float>> split_planes(const Scene& scene) {
    std::vector<std::pair<int, float>> out;
    for (const KdNode& node : kdpack::detail::scene_tree(scene).nodes())
        if (!node.is_leaf()) out.emplace_back(node.axis(), node.split());
    return out;
}

Hit brute_force(const std::vector<PrecomputedTriangle>& tris, const Ray& ray) {
    Hit hit;
    for (const PrecomputedTriangle& t : tris)
        intersect(t, ray, hit);
    return hit;
}

void expect_no_lost_hit(const Scene& scene, const std::vector<PrecomputedTriangle>& tris,
                        const std::vector<Ray>& rays, const std::string& label) {
    std::size_t hits = 0;
    const std::vector<QueryResult> results = query_every_form(scene, rays, label);
    for (std::size_t r = 0; r < rays.size(); ++r) {
        const Hit expected = brute_force(tris, rays[r]);
        hits += expected.valid() ? 1 : 0;
        const Ray& ray = rays[r];
        ASSERT_EQ(results[r].hit, expected.valid())
            << label << " ray " << r << ": origin " << ray.origin.x << " " << ray.origin.y << " "
            << ray.origin.z << " direction " << ray.direction.x << " " << ray.direction.y << " "
            << ray.direction.z << ", brute force t " << expected.t << " prim " << expected.prim;
        if (expected.valid()) {
            EXPECT_TRUE(same_bits(results[r].closest.t, expected.t))
                << label << " ray " << r << ": t " << results[r].closest.t << " vs " << expected.t;
        }
    }
    EXPECT_GT(hits, rays.size() / 4) << label << ": too few hits to mean anything";
}

class KdRobustness : public ::testing::Test {
  protected:
    Soup soup = lattice();
    std::vector<PrecomputedTriangle> tris = precompute_mesh(soup.view(), nullptr);
    std::mt19937 rng{17};
    float coord() { return std::uniform_real_distribution<float>(-0.5f, 3.5f)(rng); }
    float direction() { return std::uniform_real_distribution<float>(-1.0f, 1.0f)(rng); }
};

TEST_F(KdRobustness, RaysLyingInSplitPlanes) {
    for (Isa isa : every_isa()) {
        const Scene scene = scene_for(soup.view(), isa);
        const auto planes = split_planes(scene);
        ASSERT_FALSE(planes.empty());
        std::vector<Ray> rays;
        for (int i = 0; i < 400; ++i) {
            const auto [axis, split] = planes[static_cast<std::size_t>(i) % planes.size()];
            float o[3] = {coord(), coord(), coord()},
                  d[3] = {direction(), direction(), direction()};
            o[axis] = split;
            d[axis] = 0.0f; // in the plane: hits only triangles crossing it
            rays.push_back(Ray::half_line({o[0], o[1], o[2]}, {d[0], d[1], d[2]}));
            // And the same origin, crossing the plane's triangles at a right angle.
            d[axis] = 1.0f;
            d[(axis + 1) % 3] = d[(axis + 2) % 3] = 0.0f;
            o[axis] = split - 0.5f;
            rays.push_back(Ray::half_line({o[0], o[1], o[2]}, {d[0], d[1], d[2]}));
        }
        expect_no_lost_hit(scene, tris, rays, "in split planes, " + std::string(isa_name(isa)));
    }
}

TEST_F(KdRobustness, RaysAlongLeafBoundaries) {
    for (Isa isa : every_isa()) {
        const Scene scene = scene_for(soup.view(), isa);
        const auto planes = split_planes(scene);
        std::vector<Ray> rays;
        for (std::size_t i = 0; i < planes.size() && rays.size() < 800; ++i)
            for (std::size_t j = i + 1; j < planes.size() && rays.size() < 800; ++j) {
                const auto [a, sa] = planes[i];
                const auto [b, sb] = planes[j];
                if (a == b) continue;
                const int c = 3 - a - b; // along the third axis, on both planes at once
                float o[3], d[3] = {0, 0, 0};
                o[a] = sa;
                o[b] = sb;
                o[c] = -1.0f;
                d[c] = 1.0f;
                rays.push_back(Ray::half_line({o[0], o[1], o[2]}, {d[0], d[1], d[2]}));
                d[c] = -1.0f;
                o[c] = 4.0f;
                rays.push_back(Ray::half_line({o[0], o[1], o[2]}, {d[0], d[1], d[2]}));
            }
        expect_no_lost_hit(scene, tris, rays, "leaf boundaries, " + std::string(isa_name(isa)));
    }
}

TEST_F(KdRobustness, RaysThroughLatticeVerticesAndEdges) {
    for (Isa isa : every_isa()) {
        const Scene scene = scene_for(soup.view(), isa);
        std::vector<Ray> rays;
        for (int i = 0; i < 800; ++i) {
            // Integer lattice points (shared vertices) and edge midpoints, from random origins.
            std::uniform_int_distribution<int> cell(0, 6);
            const Point3 target{0.5f * static_cast<float>(cell(rng)),
                                static_cast<float>(cell(rng) / 2),
                                static_cast<float>(cell(rng) / 2)};
            const Point3 origin{coord(), coord(), coord()};
            rays.push_back(Ray::half_line(origin, target - origin));
        }
        expect_no_lost_hit(scene, tris, rays, "lattice points, " + std::string(isa_name(isa)));
    }
}

} // namespace

// Regression (fuzz finding tests/fuzz/findings/scene_build_tiny_triangle_far_eye): a triangle
// of denormal-to-1e-36 coordinates seen from an eye ~7 units away. The scene box is far
// narrower than one ulp of the eye's coordinates, so the slab distances to its faces round
// past each other and the exact box's interval came out empty: the Scene missed what brute
// force hits. Both traversals now grow the box by the ray's split band.
TEST(KdRobustnessTinyScene, RaysFromAfarKeepTheirHits) {
    Soup soup;
    const Point3 a{3.6734198e-40f, 2.9651476e-42f, 1.5050008e-36f};
    const Point3 b{2.4250311e-38f, 4.1143023e-38f, 2.3694385e-38f};
    const Point3 c{1.1709026e-38f, 0.0f, 0.0f};
    soup.add(a, b, c);
    const std::vector<PrecomputedTriangle> tris = precompute_mesh(soup.view(), nullptr);
    ASSERT_EQ(tris.size(), 1u) << "the triangle must be kept for the finding to mean anything";
    const Point3 eye{0.3f, -7.1f, 2.9f};
    const Point3 centroid = affine(a, b, c, 1.0f / 3, 1.0f / 3);
    std::vector<Ray> rays;
    for (const Point3& p : {a, b, c, centroid})
        rays.push_back(Ray::half_line(eye, p - eye));
    for (Isa isa : every_isa())
        expect_no_lost_hit(scene_for(soup.view(), isa), tris, rays,
                           "tiny scene, " + std::string(isa_name(isa)));
}
