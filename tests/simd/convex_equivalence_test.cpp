// Vectorization regression test, layer 1 (convex primitives): for every ISA this machine
// runs, the packet box (slab) and sphere kernels give bit-identical intervals and masks to
// the scalar references kdpack::intersect(const Box3&, const Ray&) and
// kdpack::intersect(const Sphere&, const Ray&) on >= 1,000,000 random and adversarial rays
// per kernel and ISA.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "equivalence_support.hpp"
#include "kdpack/kernels.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/slab.hpp"
#include "kdpack/sphere.hpp"

using namespace kdpack;
using namespace kdpack::test;

namespace {

constexpr std::size_t kRaysPerScale = 300'000; // x 4 scales >= 1M per kernel and ISA

Box3 make_box(std::mt19937& rng, const Scale& s) {
    Box3 box;
    box.extend(random_point(rng, s));
    box.extend(random_point(rng, s));
    switch (pick(rng, 8)) {
    case 0: // flat along one axis
        box.hi[pick(rng, 3)] = box.lo[pick(rng, 3)] = box.lo[0];
        break;
    case 1: // empty (lo > hi)
        std::swap(box.lo, box.hi);
        break;
    case 2: // unbounded on one side
        box.lo[pick(rng, 3)] = -kInfinity;
        break;
    default:
        break;
    }
    return box;
}

// A point on, inside or outside the box, and rays along axes, through faces and edges.
Ray make_box_ray(std::mt19937& rng, const Scale& s, const Box3& box) {
    auto inside = [&] {
        Point3 p;
        for (int a = 0; a < 3; ++a) {
            const float lo = std::isfinite(box.lo[a]) ? box.lo[a] : box.hi[a] - s.size;
            p[a] = lo + (box.hi[a] - lo) * uniform(rng, 0.0f, 1.0f);
        }
        return p;
    };
    Ray ray = Ray::half_line(random_point(rng, s, 3.0f), Vec3{});
    const Point3 target = inside();
    ray.direction = target - ray.origin;
    switch (pick(rng, 12)) {
    case 0: { // axis-parallel: zero components, sometimes negative zero
        const int keep = pick(rng, 3);
        for (int a = 0; a < 3; ++a)
            if (a != keep) ray.direction[a] = chance(rng, 0.5) ? 0.0f : -0.0f;
        break;
    }
    case 1: { // origin exactly on a boundary plane, running inside it (0 * inf = NaN)
        const int a = pick(rng, 3);
        ray.origin = inside();
        ray.origin[a] = chance(rng, 0.5) ? box.lo[a] : box.hi[a];
        ray.direction[a] = chance(rng, 0.5) ? 0.0f : -0.0f;
        break;
    }
    case 2: // origin inside
        ray.origin = inside();
        break;
    case 3: { // through a box corner or edge exactly
        Point3 corner = box.lo;
        for (int a = 0; a < 3; ++a)
            if (chance(rng, 0.5)) corner[a] = box.hi[a];
        ray.direction = corner - ray.origin;
        break;
    }
    case 4: {
        const float bad[] = {kNaN, kInfinity, -kInfinity};
        (chance(rng, 0.5) ? ray.origin[pick(rng, 3)] : ray.direction[pick(rng, 3)]) =
            bad[pick(rng, 3)];
        break;
    }
    case 5:
        (chance(rng, 0.5) ? ray.tmin : ray.tmax) = kNaN;
        break;
    case 6: // window shorter than the way to the box, or a line
        ray.tmax = uniform(rng, 0.0f, 1.0f);
        if (chance(rng, 0.5)) ray.tmin = -kInfinity;
        break;
    case 7:
        ray.direction = ray.direction * 1e-30f;
        break;
    default:
        break;
    }
    return ray;
}

Sphere make_sphere(std::mt19937& rng, const Scale& s) {
    Sphere sphere{random_point(rng, s), s.size * uniform(rng, 0.01f, 1.0f)};
    switch (pick(rng, 12)) {
    case 0:
        sphere.radius = chance(rng, 0.5) ? 0.0f : -sphere.radius;
        break;
    case 1:
        sphere.radius = kNaN;
        break;
    case 2: // small and far away: the catastrophic case of b^2 - 4ac
        sphere.center = random_point(rng, s, 1e4f);
        sphere.radius = s.size * 1e-3f;
        break;
    default:
        break;
    }
    return sphere;
}

Ray make_sphere_ray(std::mt19937& rng, const Scale& s, const Sphere& sphere) {
    Ray ray = Ray::half_line(random_point(rng, s, 3.0f), Vec3{});
    const float r = std::isfinite(sphere.radius) ? std::fabs(sphere.radius) : s.size;
    const Point3 target =
        sphere.center + Vec3{uniform(rng, -1.2f, 1.2f) * r, uniform(rng, -1.2f, 1.2f) * r,
                             uniform(rng, -1.2f, 1.2f) * r};
    ray.direction = target - ray.origin;
    switch (pick(rng, 10)) {
    case 0: { // tangent: offset by the radius perpendicular to the direction
        const Vec3 d{0.0f, 0.0f, 1.0f};
        ray.origin = sphere.center + Vec3{r, 0.0f, -3.0f * r};
        ray.direction = d;
        break;
    }
    case 1: // origin inside
        ray.origin = sphere.center + Vec3{0.1f * r, -0.2f * r, 0.3f * r};
        break;
    case 2: {
        const float bad[] = {kNaN, kInfinity, -kInfinity};
        (chance(rng, 0.5) ? ray.origin[pick(rng, 3)] : ray.direction[pick(rng, 3)]) =
            bad[pick(rng, 3)];
        break;
    }
    case 3: // |D|^2 below FLT_MIN, or exactly zero
        ray.direction = chance(rng, 0.5) ? Vec3{} : Vec3{1e-20f, 0.0f, 0.0f};
        break;
    case 4:
        (chance(rng, 0.5) ? ray.tmin : ray.tmax) = kNaN;
        break;
    case 5: // window inside the sphere, or a line
        ray.tmax = uniform(rng, 0.0f, 1.0f);
        if (chance(rng, 0.5)) ray.tmin = -kInfinity;
        break;
    default:
        break;
    }
    return ray;
}

template <int W, class Primitive, class MakeRay, class Kernel>
void check_convex(std::mt19937& rng, const Scale& s, const Primitive& primitive, MakeRay make_ray,
                  Kernel kernel, std::size_t& hits, std::size_t& failures) {
    alignas(64) RayPacket<W> rays;
    for (int i = 0; i < W; ++i) {
        set_ray(rays, i, make_ray(rng, s, primitive));
        rays.time[i] = 0.0f;
        rays.mask[i] = rays.id[i] = rays.flags[i] = 0;
    }
    const std::uint32_t active = random_active(rng, W);
    alignas(64) IntervalPacket<W> got;
    const std::uint32_t got_mask = kernel(rays, active, primitive, got);
    std::uint32_t want_mask = 0;
    for (int i = 0; i < W; ++i) {
        const bool on = (active >> i) & 1u;
        const Interval want = on ? intersect(primitive, ray_at(rays, i)) : Interval{};
        if (!want.empty()) want_mask |= 1u << i;
        if ((!same_bits(got.enter[i], want.enter) || !same_bits(got.exit[i], want.exit)) &&
            failures++ < 10)
            ADD_FAILURE() << "lane " << i << ": [" << got.enter[i] << ", " << got.exit[i]
                          << "] vs [" << want.enter << ", " << want.exit << "]";
    }
    if (got_mask != want_mask && failures++ < 10)
        ADD_FAILURE() << "mask " << got_mask << " vs " << want_mask;
    hits += static_cast<std::size_t>(__builtin_popcount(want_mask));
}

template <int W>
void check_isa(Isa isa) {
    const KernelTable<W>& k = kernels<W>(isa);
    std::mt19937 rng(7u + static_cast<unsigned>(isa));
    std::size_t box_rays = 0, box_hits = 0, sphere_rays = 0, sphere_hits = 0, failures = 0;
    for (const Scale& s : kScales) {
        Box3 box;
        Sphere sphere{};
        for (std::size_t p = 0; p < kRaysPerScale / W + 1; ++p) {
            if (p % 4 == 0) { // a new primitive every 4 packets
                box = make_box(rng, s);
                sphere = make_sphere(rng, s);
            }
            check_convex<W>(rng, s, box, make_box_ray, k.intersect_packet_box, box_hits, failures);
            check_convex<W>(rng, s, sphere, make_sphere_ray, k.intersect_packet_sphere, sphere_hits,
                            failures);
            box_rays += W;
            sphere_rays += W;
        }
    }
    EXPECT_EQ(failures, 0u);
    EXPECT_GE(box_rays, 1'000'000u);
    EXPECT_GE(sphere_rays, 1'000'000u);
    EXPECT_GT(box_hits, box_rays / 10);
    EXPECT_GT(sphere_hits, sphere_rays / 20);
    std::printf("[ %-6s ] W=%d: %zu rays per kernel; box hits %zu, sphere hits %zu\n",
                std::string(isa_name(isa)).c_str(), W, box_rays, box_hits, sphere_hits);
}

void check(Isa isa) {
    switch (isa_width(isa)) {
    case 4:
        return check_isa<4>(isa);
    case 8:
        return check_isa<8>(isa);
    case 16:
        return check_isa<16>(isa);
    }
    FAIL() << "no kernels of width " << isa_width(isa);
}

} // namespace

TEST(ConvexEquivalence, SomeSimdIsaIsSupported) {
    ASSERT_FALSE(supported_simd_isas().empty())
        << "no SIMD ISA (sse4/avx2/avx512) is supported here: nothing vectorized is tested";
}

TEST(ConvexEquivalence, EverySupportedIsaMatchesTheScalarReference) {
    const std::vector<Isa> isas = supported_simd_isas();
    ASSERT_FALSE(isas.empty());
    for (Isa isa : isas) {
        SCOPED_TRACE(std::string(isa_name(isa)));
        check(isa);
    }
}

TEST(ConvexEquivalence, ScalarTableAtEveryWidth) {
    check_isa<4>(Isa::scalar);
    check_isa<16>(Isa::scalar);
}
