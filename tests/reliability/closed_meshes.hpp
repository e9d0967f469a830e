// Closed (watertight) test meshes with shared vertices, for the watertightness gates: every
// edge is shared by exactly two triangles, so a ray from inside must hit some triangle.
// Generated here rather than loaded so that the gates run on a machine without ../shared.
#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "kdpack/mesh.hpp"
#include "kdpack/vec.hpp"

namespace kdpack::test {

struct ClosedMesh {
    std::string name;
    std::vector<float> positions;
    std::vector<std::uint32_t> indices;

    MeshView view() const { return {positions, indices}; }
    std::size_t triangle_count() const { return indices.size() / 3; }
    std::uint32_t add_vertex(Point3 p) {
        positions.insert(positions.end(), {p.x, p.y, p.z});
        return static_cast<std::uint32_t>(positions.size() / 3 - 1);
    }
    Point3 vertex(std::uint32_t v) const { return view().vertex(v); }
    /// Every vertex moved by `offset` (rounded to float once, so still shared and closed).
    ClosedMesh translated(Vec3 offset) const {
        ClosedMesh m = *this;
        for (std::size_t i = 0; i < m.positions.size(); ++i)
            m.positions[i] += offset[static_cast<int>(i % 3)];
        return m;
    }
};

/// The unit icosahedron subdivided `levels` times (20 * 4^levels triangles), vertices
/// projected onto the unit sphere and shared between neighbours.
inline ClosedMesh icosphere(int levels) {
    ClosedMesh m{"icosphere" + std::to_string(20u << (2 * levels)), {}, {}};
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    const Point3 base[12] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                             {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                             {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (const Point3& p : base)
        m.add_vertex(to_point(normalize(to_vec(p))));
    m.indices = {0, 11, 5,  0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                 4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3,  9,  4, 3,  4,  2, 3, 2, 6, 3,
                 6, 8,  3,  8, 9,  4, 9, 5, 2, 4, 11, 6,  2, 10, 8,  6, 7, 9, 8, 1};
    for (int level = 0; level < levels; ++level) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
        const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
            const auto key = std::minmax(a, b);
            const auto found = midpoints.find(key);
            if (found != midpoints.end()) return found->second;
            const Vec3 mid = to_vec(m.vertex(a)) + to_vec(m.vertex(b));
            const std::uint32_t v = m.add_vertex(to_point(normalize(mid)));
            midpoints.emplace(key, v);
            return v;
        };
        std::vector<std::uint32_t> next;
        next.reserve(m.indices.size() * 4);
        for (std::size_t i = 0; i < m.indices.size(); i += 3) {
            const std::uint32_t a = m.indices[i], b = m.indices[i + 1], c = m.indices[i + 2];
            const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
        }
        m.indices = std::move(next);
    }
    return m;
}

/// A closed double cone of 2 * `blades` needle triangles around the z axis (apexes at
/// z = +-half_length, a ring of radius `radius`): with many blades every triangle is a sliver.
inline ClosedMesh needle_fan(std::uint32_t blades, float radius, float half_length) {
    ClosedMesh m{"needle_fan" + std::to_string(2 * blades), {}, {}};
    const std::uint32_t top = m.add_vertex({0, 0, half_length});
    const std::uint32_t bottom = m.add_vertex({0, 0, -half_length});
    for (std::uint32_t i = 0; i < blades; ++i) {
        const float angle = 6.28318530718f * static_cast<float>(i) / static_cast<float>(blades);
        m.add_vertex({radius * std::cos(angle), radius * std::sin(angle), 0.0f});
    }
    for (std::uint32_t i = 0; i < blades; ++i) {
        const std::uint32_t a = 2 + i, b = 2 + (i + 1) % blades;
        m.indices.insert(m.indices.end(), {top, a, b, bottom, b, a});
    }
    return m;
}

} // namespace kdpack::test
