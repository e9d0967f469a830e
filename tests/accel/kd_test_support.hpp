// Test scaffolding for the kd-tree: small procedural meshes, ray sets, and an exhaustive
// reference (every triangle is considered for every ray) made fast enough for 100k rays.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include "kd_tree.hpp"
#include "kdpack/box.hpp"
#include "kdpack/mesh.hpp"
#include "kdpack/ray.hpp"
#include "kdpack/triangle_accel.hpp"

namespace kdpack::test {

/// An owning mesh for tests.
struct TestMesh {
    std::string name;
    std::vector<float> positions;
    std::vector<std::uint32_t> indices;

    MeshView view() const { return {positions, indices}; }
    std::uint32_t add_vertex(Point3 p) {
        positions.insert(positions.end(), {p.x, p.y, p.z});
        return static_cast<std::uint32_t>(positions.size() / 3 - 1);
    }
    void add_triangle(Point3 a, Point3 b, Point3 c) {
        indices.insert(indices.end(), {add_vertex(a), add_vertex(b), add_vertex(c)});
    }
    std::size_t triangle_count() const { return indices.size() / 3; }
};

inline Box3 mesh_bounds(const MeshView& mesh) {
    Box3 box;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
        box.extend(mesh.vertex(static_cast<std::uint32_t>(v)));
    return box;
}

/// Triangles with random corners around random centres in [0, 1]^3; sizes vary over two
/// orders of magnitude so that there are small triangles and big straddling ones.
inline TestMesh random_soup(std::size_t count, std::uint32_t seed) {
    TestMesh mesh{"random_soup_" + std::to_string(count), {}, {}};
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), sym(-1.0f, 1.0f);
    for (std::size_t i = 0; i < count; ++i) {
        const Point3 c{unit(rng), unit(rng), unit(rng)};
        const float size = 0.002f * std::pow(100.0f, unit(rng));
        const auto corner = [&] { return c + Vec3{sym(rng), sym(rng), sym(rng)} * size; };
        mesh.add_triangle(corner(), corner(), corner());
    }
    return mesh;
}

/// A disc of `count` triangles sharing one vertex (the cap of a cone or cylinder): the centre
/// at the origin, the rim on the unit circle in z = 0. Vertices are shared, as in a mesh file.
inline TestMesh disc_fan(std::uint32_t count) {
    TestMesh mesh{"disc_fan_" + std::to_string(count), {}, {}};
    const std::uint32_t centre = mesh.add_vertex({0.0f, 0.0f, 0.0f});
    for (std::uint32_t i = 0; i < count; ++i) {
        const double angle = 2.0 * 3.14159265358979323846 * i / count;
        mesh.add_vertex(
            {static_cast<float>(std::cos(angle)), static_cast<float>(std::sin(angle)), 0.0f});
    }
    for (std::uint32_t i = 0; i < count; ++i)
        mesh.indices.insert(mesh.indices.end(), {centre, 1 + i, 1 + (i + 1) % count});
    return mesh;
}

/// A closed unit sphere (an icosahedron subdivided `levels` times, vertices shared).
inline TestMesh icosphere(int levels) {
    TestMesh mesh{"icosphere_" + std::to_string(levels), {}, {}};
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    const Point3 base[12] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                             {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                             {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (const Point3& p : base)
        mesh.add_vertex(to_point(normalize(to_vec(p))));
    mesh.indices = {0, 11, 5,  0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                    4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3,  9,  4, 3,  4,  2, 3, 2, 6, 3,
                    6, 8,  3,  8, 9,  4, 9, 5, 2, 4, 11, 6,  2, 10, 8,  6, 7, 9, 8, 1};
    for (int level = 0; level < levels; ++level) {
        std::vector<std::uint32_t> next;
        std::vector<std::pair<std::uint64_t, std::uint32_t>> midpoints;
        const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
            const std::uint64_t key =
                (std::uint64_t{std::min(a, b)} << 32) | std::uint64_t{std::max(a, b)};
            for (const auto& [k, v] : midpoints)
                if (k == key) return v;
            const Vec3 m = to_vec(lerp(mesh.view().vertex(a), mesh.view().vertex(b), 0.5f));
            const std::uint32_t v = mesh.add_vertex(to_point(normalize(m)));
            midpoints.emplace_back(key, v);
            return v;
        };
        for (std::size_t i = 0; i < mesh.indices.size(); i += 3) {
            const std::uint32_t a = mesh.indices[i], b = mesh.indices[i + 1],
                                c = mesh.indices[i + 2];
            const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
        }
        mesh.indices = std::move(next);
    }
    return mesh;
}

/// An n x n x n grid of axis-aligned unit cubes with gaps: many triangles lie exactly in
/// shared planes (the planar-event case), and many rays run along faces.
inline TestMesh cube_grid(int n) {
    TestMesh mesh{"cube_grid_" + std::to_string(n), {}, {}};
    for (int x = 0; x < n; ++x)
        for (int y = 0; y < n; ++y)
            for (int z = 0; z < n; ++z) {
                const Point3 lo{2.0f * x, 2.0f * y, 2.0f * z};
                const auto p = [&](int i, int j, int k) {
                    return lo + Vec3{float(i), float(j), float(k)};
                };
                for (int axis = 0; axis < 3; ++axis)
                    for (int side = 0; side < 2; ++side) {
                        int c[4][3];
                        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
                        const int uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
                        for (int q = 0; q < 4; ++q) {
                            c[q][axis] = side;
                            c[q][u] = uv[q][0];
                            c[q][v] = uv[q][1];
                        }
                        const auto corner = [&](int q) { return p(c[q][0], c[q][1], c[q][2]); };
                        mesh.add_triangle(corner(0), corner(1), corner(2));
                        mesh.add_triangle(corner(0), corner(2), corner(3));
                    }
            }
    return mesh;
}

/// Random triangles all lying in the plane z = 0.5 (the scene box is flat), sized like
/// random_soup's. (Large overlapping triangles in a flat scene make any SAH tree duplicate
/// references down to the depth limit: the children's areas of a flat voxel add up to the
/// parent's, so straddling costs nothing extra.)
inline TestMesh flat_soup(std::size_t count, std::uint32_t seed) {
    TestMesh mesh{"flat_soup", {}, {}};
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), sym(-1.0f, 1.0f);
    for (std::size_t i = 0; i < count; ++i) {
        const Point3 c{unit(rng), unit(rng), 0.5f};
        const float size = 0.002f * std::pow(100.0f, unit(rng));
        const auto corner = [&] { return c + Vec3{sym(rng), sym(rng), 0.0f} * size; };
        mesh.add_triangle(corner(), corner(), corner());
    }
    return mesh;
}

/// Long thin triangles crossing the unit cube in random directions: each straddles many
/// voxels, which is where perfect splits (clipping) matter.
inline TestMesh sliver_soup(std::size_t count, std::uint32_t seed) {
    TestMesh mesh{"sliver_soup", {}, {}};
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), sym(-0.01f, 0.01f);
    for (std::size_t i = 0; i < count; ++i) {
        const Point3 a{unit(rng), unit(rng), unit(rng)}, b{unit(rng), unit(rng), unit(rng)};
        const Point3 c = lerp(a, b, 0.5f) + Vec3{sym(rng), sym(rng), sym(rng)};
        mesh.add_triangle(a, b, c);
    }
    return mesh;
}

/// Calls visit(node_index, node, voxel, depth) for every node reachable from the root,
/// depth first (below child first), as the flattener laid them out.
template <class Visit>
void walk_tree(const KdTree& tree, Visit&& visit) {
    struct Item {
        std::uint32_t index;
        Box3 voxel;
        int depth;
    };
    std::vector<Item> stack{{0, tree.bounds(), 0}};
    while (!stack.empty()) {
        const Item item = stack.back();
        stack.pop_back();
        const KdNode node = tree.nodes()[item.index];
        visit(item.index, node, item.voxel, item.depth);
        if (node.is_leaf()) continue;
        if (std::size_t{node.below_child()} + 1 >= tree.nodes().size()) {
            ADD_FAILURE() << "node " << item.index << ": child pair out of range";
            continue;
        }
        Box3 below = item.voxel, above = item.voxel;
        below.hi[node.axis()] = node.split();
        above.lo[node.axis()] = node.split();
        stack.push_back({node.below_child() + 1, above, item.depth + 1});
        stack.push_back({node.below_child(), below, item.depth + 1});
    }
}

/// Uniform random direction.
inline Vec3 random_direction(std::mt19937& rng) {
    std::normal_distribution<float> g(0.0f, 1.0f);
    for (;;) {
        const Vec3 d{g(rng), g(rng), g(rng)};
        if (length_squared(d) > 1e-6f) return normalize(d);
    }
}

/// A mix of rays for `box`: from outside aimed at random points inside, from inside in random
/// directions, axis-parallel ones, lines (tmin = -inf), and random [tmin, tmax] windows.
inline std::vector<Ray> random_rays(const Box3& box, std::size_t count, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const Vec3 diag = box.diagonal();
    const float radius = length(diag);
    const auto inside = [&] {
        return box.lo + Vec3{diag.x * unit(rng), diag.y * unit(rng), diag.z * unit(rng)};
    };
    std::vector<Ray> rays;
    rays.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
        Ray ray;
        switch (i % 6) {
        case 0:
        case 1: { // from outside towards the scene
            const Point3 target = inside();
            ray.origin = box.center() + random_direction(rng) * radius;
            ray.direction = target - ray.origin;
            break;
        }
        case 2: // from inside
            ray.origin = inside();
            ray.direction = random_direction(rng);
            break;
        case 3: { // axis-parallel from inside (zero direction components)
            ray.origin = inside();
            Vec3 d{};
            d[static_cast<int>(i / 6 % 3)] = unit(rng) < 0.5f ? -1.0f : 1.0f;
            ray.direction = d;
            break;
        }
        case 4: // a line through the scene
            ray = Ray::line(inside(), random_direction(rng));
            break;
        default: { // a window [tmin, tmax] on a ray from inside
            ray.origin = inside();
            ray.direction = random_direction(rng) * (0.5f + unit(rng));
            ray.tmin = radius * 0.3f * unit(rng);
            ray.tmax = ray.tmin + radius * 0.5f * unit(rng);
            break;
        }
        }
        rays.push_back(ray);
    }
    return rays;
}

/// Exhaustive reference: every valid triangle is tested for every ray, in primitive order
/// (so of two triangles hit at the same t the lower id wins). To make that affordable the
/// triangles are sorted along a Morton curve and grouped in chunks of 64 whose padded boxes
/// let a ray skip a chunk only when it cannot hit anything in it.
class BruteForce {
  public:
    explicit BruteForce(const MeshView& mesh) {
        tris_ = precompute_mesh(mesh, nullptr);
        std::vector<Box3> boxes(tris_.size());
        Box3 all;
        for (std::size_t i = 0; i < tris_.size(); ++i) {
            for (int c = 0; c < 3; ++c)
                boxes[i].extend(mesh.corner(tris_[i].prim, c));
            all.extend(boxes[i]);
        }
        std::vector<std::pair<std::uint64_t, std::uint32_t>> order(tris_.size());
        for (std::size_t i = 0; i < tris_.size(); ++i)
            order[i] = {morton(boxes[i].center(), all), static_cast<std::uint32_t>(i)};
        std::sort(order.begin(), order.end());
        for (std::size_t begin = 0; begin < order.size(); begin += kChunk) {
            Chunk chunk;
            chunk.begin = static_cast<std::uint32_t>(begin);
            chunk.end = static_cast<std::uint32_t>(std::min(order.size(), begin + kChunk));
            for (std::uint32_t i = chunk.begin; i < chunk.end; ++i) {
                sorted_.push_back(tris_[order[i].second]);
                chunk.box.extend(boxes[order[i].second]);
            }
            // Pad generously: skipping a chunk must never lose a hit to rounding.
            const Vec3 d = chunk.box.diagonal();
            const float pad =
                1e-3f * std::max({d.x, d.y, d.z}) +
                1e-5f * std::max({std::fabs(chunk.box.lo.x), std::fabs(chunk.box.lo.y),
                                  std::fabs(chunk.box.lo.z), std::fabs(chunk.box.hi.x),
                                  std::fabs(chunk.box.hi.y), std::fabs(chunk.box.hi.z)}) +
                1e-30f;
            chunk.box.lo = chunk.box.lo - Vec3{pad, pad, pad};
            chunk.box.hi = chunk.box.hi + Vec3{pad, pad, pad};
            chunks_.push_back(chunk);
        }
    }

    /// Closest hit (lowest prim on exact ties); hit.prim == kInvalidPrim on a miss.
    Hit closest(const Ray& ray) const {
        Hit best;
        Hit candidate;
        for (const Chunk& chunk : chunks_) {
            if (!may_hit(chunk, ray, best.t)) continue;
            for (std::uint32_t i = chunk.begin; i < chunk.end; ++i) {
                candidate = Hit{};
                if (intersect(sorted_[i], ray, candidate) &&
                    (candidate.t < best.t || (candidate.t == best.t && candidate.prim < best.prim)))
                    best = candidate;
            }
        }
        return best;
    }
    /// Whether any triangle is hit within the ray's window.
    bool any(const Ray& ray) const {
        Hit scratch;
        for (const Chunk& chunk : chunks_) {
            if (!may_hit(chunk, ray, kInfinity)) continue;
            for (std::uint32_t i = chunk.begin; i < chunk.end; ++i)
                if (intersect(sorted_[i], ray, scratch)) return true;
        }
        return false;
    }
    /// The valid triangles in primitive order.
    std::span<const PrecomputedTriangle> triangles() const { return tris_; }
    /// The valid triangle with primitive id `prim`, or nullptr.
    const PrecomputedTriangle* find(std::uint32_t prim) const {
        const auto it = std::lower_bound(
            tris_.begin(), tris_.end(), prim,
            [](const PrecomputedTriangle& t, std::uint32_t p) { return t.prim < p; });
        return it != tris_.end() && it->prim == prim ? &*it : nullptr;
    }

  private:
    static constexpr std::size_t kChunk = 64;
    struct Chunk {
        Box3 box;
        std::uint32_t begin, end;
    };

    static std::uint64_t morton(Point3 p, const Box3& box) {
        std::uint64_t code = 0;
        std::uint32_t q[3];
        for (int k = 0; k < 3; ++k) {
            const float extent = box.hi[k] - box.lo[k];
            const float f = extent > 0.0f ? (p[k] - box.lo[k]) / extent : 0.0f;
            q[k] = static_cast<std::uint32_t>(std::clamp(f, 0.0f, 1.0f) * 1023.0f);
        }
        for (int bit = 9; bit >= 0; --bit)
            for (int k = 0; k < 3; ++k)
                code = (code << 1) | ((q[k] >> bit) & 1u);
        return code;
    }

    // Ray against the padded chunk box in double precision (no 0 * inf: parallel axes are
    // checked by containment).
    static bool may_hit(const Chunk& chunk, const Ray& ray, float tmax_bound) {
        double t0 = ray.tmin, t1 = std::min(ray.tmax, tmax_bound);
        for (int k = 0; k < 3; ++k) {
            const double o = ray.origin[k], d = ray.direction[k];
            const double lo = chunk.box.lo[k], hi = chunk.box.hi[k];
            if (d == 0.0) {
                if (o < lo || o > hi) return false;
                continue;
            }
            double a = (lo - o) / d, b = (hi - o) / d;
            if (a > b) std::swap(a, b);
            t0 = std::max(t0, a);
            t1 = std::min(t1, b);
        }
        return t0 <= t1 * (1.0 + 1e-9) + 1e-30;
    }

    std::vector<PrecomputedTriangle> tris_;
    std::vector<PrecomputedTriangle> sorted_;
    std::vector<Chunk> chunks_;
};

/// Compares the tree with the reference on `rays` (closest hit and any-hit), in parallel.
/// Returns the number of rays that hit, so callers can check the test was not vacuous.
inline std::size_t expect_matches_brute_force(const KdTree& tree, const BruteForce& reference,
                                              std::span<const Ray> rays, const std::string& label) {
    std::atomic<std::size_t> hits{0}, failures{0};
    tbb::parallel_for(std::size_t{0}, rays.size(), [&](std::size_t i) {
        const Ray& ray = rays[i];
        const Hit expected = reference.closest(ray);
        Ray traced = ray;
        Hit got;
        const bool hit = tree.intersect(traced, got);
        const bool occluded = tree.occluded(ray);
        const bool expected_any = reference.any(ray);
        bool ok =
            hit == expected.valid() && occluded == expected_any && expected_any == expected.valid();
        if (ok && hit) {
            hits.fetch_add(1, std::memory_order_relaxed);
            // Same t up to a tie tolerance, and then either the same prim or a real tie: the
            // other prim must itself be hit at (nearly) that t.
            const float tol = 1e-5f * (std::fabs(expected.t) + 1e-3f);
            ok = traced.tmax == got.t && std::fabs(got.t - expected.t) <= tol &&
                 got.t >= ray.tmin && got.t <= ray.tmax;
            if (ok && got.prim != expected.prim) {
                const PrecomputedTriangle* own = reference.find(got.prim);
                Hit own_hit;
                ok = own != nullptr && intersect(*own, ray, own_hit) && own_hit.t == got.t;
            }
        }
        if (!ok && failures.fetch_add(1) < 5) {
            ADD_FAILURE() << label << " ray " << i << " o=(" << ray.origin.x << "," << ray.origin.y
                          << "," << ray.origin.z << ") d=(" << ray.direction.x << ","
                          << ray.direction.y << "," << ray.direction.z << ") window=[" << ray.tmin
                          << "," << ray.tmax << "] kd: hit=" << hit << " t=" << got.t
                          << " prim=" << got.prim << " occluded=" << occluded
                          << " | brute: t=" << expected.t << " prim=" << expected.prim
                          << " any=" << expected_any;
        }
    });
    EXPECT_EQ(failures.load(), 0u) << label << ": " << failures.load() << " of " << rays.size()
                                   << " rays disagree with brute force";
    return hits.load();
}

} // namespace kdpack::test
