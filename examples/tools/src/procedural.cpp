#include "kdpack_tools/procedural.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "kdpack/error.hpp"
#include "kdpack_tools/random.hpp"

namespace kdpack::tools {

namespace {

void push_vertex(Mesh& m, Point3 p) {
    m.positions.insert(m.positions.end(), {p.x, p.y, p.z});
}

void push_triangle(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    m.indices.insert(m.indices.end(), {a, b, c});
}

Point3 vertex_of(const Mesh& m, std::uint32_t v) {
    const std::size_t i = 3 * std::size_t{v}; // 3 * v in 32 bits would wrap past 1.4e9 vertices
    return {m.positions[i], m.positions[i + 1], m.positions[i + 2]};
}

/// Triangles of a (columns x rows) lattice of vertices numbered row by row from `base`; with
/// the lattice's first axis along +u and second along +v the triangles face u x v.
void push_lattice(Mesh& m, std::uint32_t base, std::size_t columns, std::size_t rows) {
    for (std::size_t j = 0; j + 1 < rows; ++j) {
        for (std::size_t i = 0; i + 1 < columns; ++i) {
            const auto a = static_cast<std::uint32_t>(base + j * columns + i);
            const auto b = a + 1;
            const auto d = static_cast<std::uint32_t>(a + columns);
            const auto c = d + 1;
            push_triangle(m, a, b, d);
            push_triangle(m, b, c, d);
        }
    }
}

/// The terrain's height at (x, z), both in [-1, 1]: a fixed sum of sinusoids, in [0, 0.26].
float terrain_height(float x, float z) {
    return 0.13f + 0.06f * std::sin(3.1f * x + 0.5f) * std::cos(2.7f * z) +
           0.04f * std::sin(7.3f * x + 5.1f * z) + 0.02f * std::cos(13.7f * x - 11.3f * z + 1.3f) +
           0.01f * std::sin(29.0f * x + 31.0f * z);
}

} // namespace

Mesh make_icosphere(int subdivisions, float radius, Point3 center) {
    if (subdivisions < 0 || subdivisions > 10)
        throw Error(ErrorCode::invalid_argument, "make_icosphere: subdivisions must be in [0, 10]");
    // The regular icosahedron on (0, +-1, +-phi) and its cyclic permutations, faces wound
    // counter-clockwise seen from outside.
    const float phi = std::numbers::phi_v<float>;
    Mesh m;
    m.name = "icosphere";
    for (const Vec3 v : {Vec3{-1, phi, 0}, Vec3{1, phi, 0}, Vec3{-1, -phi, 0}, Vec3{1, -phi, 0},
                         Vec3{0, -1, phi}, Vec3{0, 1, phi}, Vec3{0, -1, -phi}, Vec3{0, 1, -phi},
                         Vec3{phi, 0, -1}, Vec3{phi, 0, 1}, Vec3{-phi, 0, -1}, Vec3{-phi, 0, 1}})
        push_vertex(m, to_point(normalize(v)));
    m.indices = {0, 11, 5,  0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                 4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3,  9,  4, 3,  4,  2, 3, 2, 6, 3,
                 6, 8,  3,  8, 9,  4, 9, 5, 2, 4, 11, 6,  2, 10, 8,  6, 7, 9, 8, 1};

    for (int level = 0; level < subdivisions; ++level) {
        // One midpoint per edge, shared by both triangles of the edge: that keeps it closed.
        std::unordered_map<std::uint64_t, std::uint32_t> midpoint;
        auto middle = [&](std::uint32_t a, std::uint32_t b) {
            const std::uint64_t key = std::uint64_t{std::min(a, b)} << 32 | std::max(a, b);
            const auto [it, inserted] =
                midpoint.try_emplace(key, static_cast<std::uint32_t>(m.vertex_count()));
            if (inserted)
                push_vertex(
                    m, to_point(normalize(to_vec(lerp(vertex_of(m, a), vertex_of(m, b), 0.5f)))));
            return it->second;
        };
        std::vector<std::uint32_t> finer;
        finer.reserve(4 * m.indices.size());
        for (std::size_t t = 0; t < m.indices.size(); t += 3) {
            const std::uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
            const std::uint32_t ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
            finer.insert(finer.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
        }
        m.indices = std::move(finer);
    }
    for (std::size_t i = 0; i < m.positions.size(); i += 3)
        for (int axis = 0; axis < 3; ++axis)
            m.positions[i + axis] = center[axis] + radius * m.positions[i + axis];
    return m;
}

Mesh make_jittered_sphere(std::size_t target_triangles, std::uint64_t seed, float radius,
                          Point3 center, float jitter) {
    if (!(jitter >= 0.0f && jitter <= 0.24f))
        throw Error(ErrorCode::invalid_argument,
                    "make_jittered_sphere: jitter must be in [0, 0.24]");
    // rings - 1 latitude bands of `slices` cells: 2 slices (rings - 1) triangles (the polar
    // bands are fans). slices ~ 2 rings keeps the cells roughly square.
    const std::size_t target = std::max<std::size_t>(target_triangles, 24);
    const auto rings = std::max<std::size_t>(
        3, static_cast<std::size_t>(std::lround(std::sqrt(static_cast<double>(target) / 4.0))));
    const auto slices = std::max<std::size_t>(
        4,
        static_cast<std::size_t>(std::lround(static_cast<double>(target) / (2.0 * (rings - 1)))));
    const float d_theta = std::numbers::pi_v<float> / static_cast<float>(rings);
    const float d_phi = 2.0f * std::numbers::pi_v<float> / static_cast<float>(slices);

    Mesh m;
    m.name = "jittered_sphere";
    Rng rng(seed);
    auto on_sphere = [&](float theta, float phi) {
        return Point3{center.x + radius * std::sin(theta) * std::cos(phi),
                      center.y + radius * std::cos(theta),
                      center.z - radius * std::sin(theta) * std::sin(phi)};
    };
    push_vertex(m, on_sphere(0.0f, 0.0f)); // north pole, index 0
    for (std::size_t r = 1; r < rings; ++r) {
        for (std::size_t s = 0; s < slices; ++s) {
            // Moving each corner by less than a quarter cell in theta and phi keeps both
            // triangles of every cell (split along its b-c diagonal) oriented: no fold-over.
            const float theta =
                (static_cast<float>(r) + jitter * rng.uniform(-1.0f, 1.0f)) * d_theta;
            const float phi = (static_cast<float>(s) + jitter * rng.uniform(-1.0f, 1.0f)) * d_phi;
            push_vertex(m, on_sphere(theta, phi));
        }
    }
    const auto south = static_cast<std::uint32_t>(m.vertex_count());
    push_vertex(m, on_sphere(std::numbers::pi_v<float>, 0.0f));

    auto ring_vertex = [&](std::size_t r, std::size_t s) {
        return static_cast<std::uint32_t>(1 + (r - 1) * slices + s % slices);
    };
    for (std::size_t s = 0; s < slices; ++s)
        push_triangle(m, 0, ring_vertex(1, s), ring_vertex(1, s + 1));
    for (std::size_t r = 1; r + 1 < rings; ++r) {
        for (std::size_t s = 0; s < slices; ++s) {
            const std::uint32_t a = ring_vertex(r, s), b = ring_vertex(r, s + 1);
            const std::uint32_t c = ring_vertex(r + 1, s), d = ring_vertex(r + 1, s + 1);
            push_triangle(m, a, c, b);
            push_triangle(m, b, c, d);
        }
    }
    for (std::size_t s = 0; s < slices; ++s)
        push_triangle(m, south, ring_vertex(rings - 1, s + 1), ring_vertex(rings - 1, s));
    return m;
}

Mesh make_needle_fan(std::size_t blades, float length, float radius, Point3 center) {
    if (blades < 3) throw Error(ErrorCode::invalid_argument, "make_needle_fan: needs >= 3 blades");
    Mesh m;
    m.name = "needle_fan";
    push_vertex(m, center + Vec3{0.0f, 0.5f * length, 0.0f});  // 0: top apex
    push_vertex(m, center + Vec3{0.0f, -0.5f * length, 0.0f}); // 1: bottom apex
    for (std::size_t k = 0; k < blades; ++k) {
        const float a =
            2.0f * std::numbers::pi_v<float> * static_cast<float>(k) / static_cast<float>(blades);
        push_vertex(m, center + Vec3{radius * std::cos(a), 0.0f, radius * std::sin(a)});
    }
    for (std::size_t k = 0; k < blades; ++k) {
        const auto here = static_cast<std::uint32_t>(2 + k);
        const auto next = static_cast<std::uint32_t>(2 + (k + 1) % blades);
        push_triangle(m, 0, next, here);
        push_triangle(m, 1, here, next);
    }
    return m;
}

Mesh make_random_soup(std::size_t n, std::uint64_t seed, const Box3& box, float size) {
    if (box.empty()) throw Error(ErrorCode::invalid_argument, "make_random_soup: empty box");
    Mesh m;
    m.name = "random_soup";
    m.positions.reserve(9 * n);
    m.indices.reserve(3 * n);
    Rng rng(seed);
    const float reach = size * length(box.diagonal());
    for (std::size_t t = 0; t < n; ++t) {
        Point3 c;
        for (int axis = 0; axis < 3; ++axis)
            c[axis] = rng.uniform(box.lo[axis], box.hi[axis]);
        for (int corner = 0; corner < 3; ++corner) {
            Point3 p;
            for (int axis = 0; axis < 3; ++axis)
                p[axis] = std::clamp(c[axis] + reach * rng.uniform(-1.0f, 1.0f), box.lo[axis],
                                     box.hi[axis]);
            push_vertex(m, p);
        }
        const auto base = static_cast<std::uint32_t>(3 * t);
        push_triangle(m, base, base + 1, base + 2);
    }
    return m;
}

Mesh make_grid(std::size_t n) {
    Mesh m;
    m.name = "grid";
    // z varies fastest, so the lattice's first axis is +z and its second +x: z x x = +y.
    for (std::size_t i = 0; i <= n; ++i)
        for (std::size_t j = 0; j <= n; ++j)
            push_vertex(m, {static_cast<float>(i), 0.0f, static_cast<float>(j)});
    push_lattice(m, 0, n + 1, n + 1);
    return m;
}

Mesh make_terrain(std::size_t resolution) {
    if (resolution == 0) throw Error(ErrorCode::invalid_argument, "make_terrain: resolution 0");
    Mesh m;
    m.name = "terrain";
    const std::size_t side = resolution + 1;
    m.positions.reserve(3 * side * side);
    const float step = 2.0f / static_cast<float>(resolution);
    for (std::size_t i = 0; i < side; ++i) {
        const float x = -1.0f + step * static_cast<float>(i);
        for (std::size_t j = 0; j < side; ++j) {
            const float z = -1.0f + step * static_cast<float>(j);
            push_vertex(m, {x, terrain_height(x, z), z});
        }
    }
    push_lattice(m, 0, side, side);
    return m;
}

void append(Mesh& a, const Mesh& b) {
    const auto base = static_cast<std::uint32_t>(a.vertex_count());
    a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
    a.indices.reserve(a.indices.size() + b.indices.size());
    for (const std::uint32_t i : b.indices)
        a.indices.push_back(base + i);
}

namespace {

/// One face of an axis-aligned box as a `cells` x `cells` lattice: corner + s u + t v for
/// s, t in [0, 1], facing u x v.
void append_panel(Mesh& m, Point3 corner, Vec3 u, Vec3 v, std::size_t cells) {
    const auto base = static_cast<std::uint32_t>(m.vertex_count());
    const float inv = 1.0f / static_cast<float>(cells);
    for (std::size_t j = 0; j <= cells; ++j)
        for (std::size_t i = 0; i <= cells; ++i)
            push_vertex(m, corner + (static_cast<float>(i) * inv) * u +
                               (static_cast<float>(j) * inv) * v);
    push_lattice(m, base, cells + 1, cells + 1);
}

} // namespace

Mesh default_scene() {
    constexpr float kHalf = 10.0f; // terrain spans x, z in [-10, 10]
    Mesh scene = make_terrain(512);
    scene.name = "default";
    for (std::size_t i = 0; i < scene.positions.size(); ++i)
        scene.positions[i] *= kHalf;

    // The room, walls facing inwards (u x v points into the room), 16 x 16 cells per wall.
    const Box3 room{{-10.5f, -0.5f, -10.5f}, {10.5f, 8.0f, 10.5f}};
    const Vec3 dx{room.hi.x - room.lo.x, 0, 0}, dy{0, room.hi.y - room.lo.y, 0},
        dz{0, 0, room.hi.z - room.lo.z};
    const Point3 lo = room.lo, hi = room.hi;
    append_panel(scene, lo, dz, dx, 16);                 // floor, faces +y
    append_panel(scene, {lo.x, hi.y, lo.z}, dx, dz, 16); // ceiling, faces -y
    append_panel(scene, lo, dx, dy, 16);                 // z = lo wall, faces +z
    append_panel(scene, {lo.x, lo.y, hi.z}, dy, dx, 16); // z = hi wall, faces -z
    append_panel(scene, lo, dy, dz, 16);                 // x = lo wall, faces +x
    append_panel(scene, {hi.x, lo.y, lo.z}, dz, dy, 16); // x = hi wall, faces -x

    // Four spheres resting on the hills, partly sunk in so they touch the ground.
    struct Ball {
        float x, z, radius;
    };
    for (const Ball b : {Ball{-4.0f, -3.0f, 2.0f}, Ball{3.5f, -4.5f, 1.5f}, Ball{4.5f, 3.5f, 1.8f},
                         Ball{-3.0f, 4.5f, 1.2f}}) {
        const float ground = kHalf * terrain_height(b.x / kHalf, b.z / kHalf);
        append(scene, make_icosphere(5, b.radius, {b.x, ground + 0.8f * b.radius, b.z}));
    }
    return scene;
}

} // namespace kdpack::tools
