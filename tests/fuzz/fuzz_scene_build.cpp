// libFuzzer target: bytes -> triangle soup -> kdpack::Scene -> rays, every answer checked
// against brute force over the precomputed triangles (the same kernel the tree runs). Aborts
// on any disagreement, on a malformed hit, and on any exception other than the documented
// kdpack::Error of the constructor.
//
// Input layout (every field optional; a short input just gives fewer triangles or rays):
//   byte 0        mode: bit 0 = raw float32 coordinates (NaN, Inf, denormals, 1e30 ...),
//                 else int8 lattice coordinates / 4 (coincident vertices, shared edges and
//                 triangles lying in split planes are common); bits 1-3 = max_depth / 4;
//                 bit 4 = strict
//   byte 1        triangle count (capped by the bytes present)
//   triangles     9 coordinates each
//   the rest      rays: origin and direction (6 coordinates each, same encoding)
// Besides those rays, every triangle gets rays from a data-chosen point at its vertices and
// centroid, and axis-parallel lines through them (rays in split planes and along leaf
// boundaries).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include "kdpack/error.hpp"
#include "kdpack/scene.hpp"
#include "kdpack/triangle_accel.hpp"

namespace {

using namespace kdpack;

/// Reads coordinates from the fuzz input in one of the two encodings.
class Reader {
  public:
    Reader(std::span<const std::uint8_t> bytes, bool raw) : bytes_(bytes), raw_(raw) {}
    std::size_t coordinate_size() const { return raw_ ? 4 : 1; }
    std::size_t remaining_coordinates() const { return (bytes_.size() - pos_) / coordinate_size(); }
    float next() {
        if (raw_) {
            float f;
            std::memcpy(&f, bytes_.data() + pos_, sizeof f);
            pos_ += sizeof f;
            return f;
        }
        return static_cast<float>(static_cast<std::int8_t>(bytes_[pos_++])) * 0.25f;
    }
    Vec3 next_vec() {
        const float x = next(), y = next();
        return {x, y, next()};
    }

  private:
    std::span<const std::uint8_t> bytes_;
    bool raw_;
    std::size_t pos_ = 0;
};

[[noreturn]] void fail(const char* what, std::size_t ray, const Ray& r, const Hit& got,
                       const Hit& expected) {
    std::fprintf(stderr,
                 "fuzz_scene_build: %s: ray %zu o=(%a,%a,%a) d=(%a,%a,%a) [%a,%a]: scene t=%a "
                 "prim=%u, brute force t=%a prim=%u\n",
                 what, ray, r.origin.x, r.origin.y, r.origin.z, r.direction.x, r.direction.y,
                 r.direction.z, r.tmin, r.tmax, got.t, got.prim, expected.t, expected.prim);
    std::abort();
}

bool well_formed(const Hit& h) {
    return std::isfinite(h.t) && h.u >= 0.0f && h.u <= 1.0f && h.v >= 0.0f && h.v <= 1.0f &&
           h.prim != kInvalidPrim;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 2) return 0;
    const std::uint8_t mode = data[0];
    Reader in({data + 2, size - 2}, (mode & 1) != 0);
    SceneOptions options;
    options.build.threads = 1; // the tree is bit-identical for every thread count
    options.build.max_depth = 4 * ((mode >> 1) & 7);
    options.strict = (mode & 16) != 0;

    const std::size_t triangles = std::min<std::size_t>(data[1], in.remaining_coordinates() / 9);
    std::vector<float> positions;
    for (std::size_t i = 0; i < 9 * triangles; ++i)
        positions.push_back(in.next());
    std::vector<std::uint32_t> indices(3 * triangles);
    for (std::size_t i = 0; i < indices.size(); ++i)
        indices[i] = static_cast<std::uint32_t>(i);
    const MeshView mesh{positions, indices};

    std::vector<Ray> rays;
    while (in.remaining_coordinates() >= 6 && rays.size() < 64) {
        const Vec3 o = in.next_vec();
        rays.push_back(Ray::half_line({o.x, o.y, o.z}, in.next_vec()));
    }
    const Point3 eye = rays.empty() ? Point3{0.3f, -7.1f, 2.9f} : rays.front().origin;
    for (std::size_t t = 0; t < std::min<std::size_t>(triangles, 64); ++t) {
        Point3 c[3];
        for (int k = 0; k < 3; ++k)
            c[k] = mesh.corner(static_cast<std::uint32_t>(t), k);
        const Point3 centroid = affine(c[0], c[1], c[2], 1.0f / 3, 1.0f / 3);
        for (const Point3& p : {c[0], c[1], c[2], centroid})
            rays.push_back(Ray::half_line(eye, p - eye));
        for (int axis = 0; axis < 3; ++axis) {
            Vec3 d{0, 0, 0};
            d[axis] = 1.0f;
            rays.push_back(Ray::line(centroid, d));
            rays.push_back(Ray::line(c[axis], d));
        }
    }

    Scene scene;
    try {
        scene = Scene(mesh, options);
    } catch (const Error& e) {
        // Only the documented errors: a strict build rejecting a non-finite vertex.
        if (e.code() != ErrorCode::invalid_mesh || !options.strict) {
            std::fprintf(stderr, "fuzz_scene_build: unexpected error %s\n", e.what());
            std::abort();
        }
        return 0;
    }
    const std::vector<PrecomputedTriangle> tris = precompute_mesh(mesh, nullptr);
    if (scene.report().triangles.kept != tris.size()) {
        std::fprintf(stderr, "fuzz_scene_build: kept %zu triangles, precompute kept %zu\n",
                     static_cast<std::size_t>(scene.report().triangles.kept), tris.size());
        std::abort();
    }

    std::vector<Hit> stream_hits(rays.size());
    std::vector<std::uint8_t> stream_occluded(rays.size());
    scene.intersect(rays, stream_hits);
    scene.occluded(rays, stream_occluded);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const Ray& ray = rays[i];
        Hit expected;
        bool any = false;
        for (const PrecomputedTriangle& tri : tris) {
            Hit h;
            if (intersect(tri, ray, h)) {
                any = true;
                if (h.t < expected.t) expected = h;
            }
        }
        Ray traced = ray;
        Hit got;
        const bool hit = scene.intersect(traced, got);
        if (hit != any) fail("hit/miss differs", i, ray, got, expected);
        if (scene.occluded(ray) != any) fail("occluded differs", i, ray, got, expected);
        if ((stream_occluded[i] != 0) != any)
            fail("stream occluded differs", i, ray, got, expected);
        if (stream_hits[i].prim != kInvalidPrim) {
            if (!hit || stream_hits[i].t != got.t)
                fail("stream hit differs from the single ray", i, ray, stream_hits[i], got);
        } else if (hit) {
            fail("stream missed", i, ray, stream_hits[i], expected);
        }
        if (!hit) continue;
        if (!well_formed(got) || traced.tmax != got.t || !ray.contains(got.t))
            fail("malformed hit", i, ray, got, expected);
        // Same t up to ties within rounding; another prim must itself be hit at that t.
        const float tol = 1e-5f * (std::fabs(expected.t) + 1e-3f);
        if (!(std::fabs(got.t - expected.t) <= tol)) fail("t differs", i, ray, got, expected);
        if (got.prim != expected.prim) {
            const auto own = std::find_if(tris.begin(), tris.end(),
                                          [&](const auto& tri) { return tri.prim == got.prim; });
            Hit own_hit;
            if (own == tris.end() || !intersect(*own, ray, own_hit) || own_hit.t != got.t)
                fail("prim not hit at its t", i, ray, got, expected);
        }
    }
    return 0;
}
