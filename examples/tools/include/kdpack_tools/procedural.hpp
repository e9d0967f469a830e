// Deterministic procedural meshes for tests and benchmarks: closed spheres and slivers for the
// watertightness gates (docs/robustness.md), soups and grids for the brute-force equivalence tests,
// and the benchmark driver's built-in default scene. Same arguments, same triangles, on every
// machine (kdpack::tools::Rng, no std distributions). y is up, as in the shared scenes.
#pragma once

#include <cstddef>
#include <cstdint>

#include "kdpack/box.hpp"
#include "kdpack_tools/mesh_io.hpp"

namespace kdpack::tools {

/// Icosahedron subdivided `subdivisions` times (20 * 4^s triangles) and projected onto the
/// sphere. Closed and watertight: neighbouring triangles share vertex indices, every edge is
/// shared by exactly two triangles, and all triangles are oriented outwards.
Mesh make_icosphere(int subdivisions, float radius = 1.0f, Point3 center = {});

/// A latitude-longitude sphere of about `target_triangles` triangles (at least 24) whose
/// vertices are jittered along the surface by up to `jitter` of a cell in each direction (0..0.24),
/// seeded. Closed and watertight like the icosphere; poles are single shared vertices.
Mesh make_jittered_sphere(std::size_t target_triangles, std::uint64_t seed, float radius = 1.0f,
                          Point3 center = {}, float jitter = 0.2f);

/// A closed double cone of `blades` * 2 needle triangles around the y axis: two apexes at
/// +-length/2 and a ring of `blades` vertices of the given radius. With many blades and a
/// small radius every triangle is a sliver (width ~ 2 pi radius / blades), a classic
/// watertightness trap. Closed: every edge shared by exactly two triangles.
Mesh make_needle_fan(std::size_t blades, float length = 1.0f, float radius = 0.01f,
                     Point3 center = {});

/// `n` independent triangles (3 vertices each, nothing shared), seeded: each has a centre
/// uniform in `box` and corners within `size` * (box diagonal length) of it, clamped to the box.
Mesh make_random_soup(std::size_t n, std::uint64_t seed,
                      const Box3& box = {{0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f}},
                      float size = 0.05f);

/// A flat n x n grid of unit-spaced quads in the plane y = 0, x and z in [0, n], split into
/// 2 n^2 triangles with shared vertices. Vertex coordinates are exact integers, so rays can be
/// aimed exactly at shared edges and vertices.
Mesh make_grid(std::size_t n);

/// A heightfield over x, z in [-1, 1]: (resolution + 1)^2 vertices, 2 resolution^2 triangles,
/// heights in about [0, 0.25] from a fixed sum of sinusoids (smooth hills, no noise library).
Mesh make_terrain(std::size_t resolution);

/// Appends `b` to `a` (offsetting b's indices); the result keeps a's name.
void append(Mesh& a, const Mesh& b);

/// The benchmark driver's built-in scene (about 600k triangles, built in tens of ms): a
/// 512 x 512 terrain 20 units across inside a closed room (tessellated walls and ceiling, so
/// every diffuse ray hits something), four icospheres (subdivision 5) resting on the terrain
/// to cast shadows and occlude ambient rays. Named "default"; its camera is in camera.hpp.
Mesh default_scene();

} // namespace kdpack::tools
