// Packets at any address: a RayPacket<W>/HitPacket<W> placed where malloc or a C caller puts
// it (16 bytes, 4 bytes, or an odd multiple of the lane size off its alignas) is traced
// exactly like an aligned copy, on every ISA and query form, closest hit and occlusion
// (docs/api.md, "Packets"). Before, AVX2 crashed on a 16-byte aligned RayPacket<8>.
//
// Such an object is misaligned by the letter of C++ (the types are alignas(4 W) for Embree's
// layout), which UndefinedBehaviorSanitizer's alignment check reports on every access: this
// test is outside `make sanitize` (Makefile, SANITIZE_EXCLUDE) for that reason alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "kdpack/scene.hpp"
#include "scene_queries.hpp"

using namespace kdpack;
using namespace kdpack::test;

namespace {

template <int W>
struct Placed {
    alignas(64) unsigned char rays[sizeof(RayPacket<W>) + 64];
    alignas(64) unsigned char hits[sizeof(HitPacket<W>) + 64];
};

template <int W>
void check_offset(const Scene& scene, const std::vector<Ray>& rays, std::size_t offset,
                  const std::string& where) {
    int valid[W];
    std::fill(valid, valid + W, -1);
    valid[W - 1] = 0; // an inactive lane stays untouched
    for (std::size_t base = 0; base + W <= rays.size(); base += W) {
        RayPacket<W> aligned_rays;
        HitPacket<W> aligned_hits;
        clear_hits(aligned_hits);
        for (int i = 0; i < W; ++i)
            set_ray(aligned_rays, i, rays[base + i]);
        Placed<W> placed;
        std::memcpy(placed.rays + offset, &aligned_rays, sizeof aligned_rays);
        std::memcpy(placed.hits + offset, &aligned_hits, sizeof aligned_hits);
        auto* moved_rays = std::launder(reinterpret_cast<RayPacket<W>*>(placed.rays + offset));
        auto* moved_hits = std::launder(reinterpret_cast<HitPacket<W>*>(placed.hits + offset));

        RayPacket<W> shadow = aligned_rays;
        scene.intersect(aligned_rays, aligned_hits, valid);
        scene.intersect(*moved_rays, *moved_hits, valid);
        ASSERT_EQ(std::memcmp(moved_rays, &aligned_rays, sizeof aligned_rays), 0) << where;
        ASSERT_EQ(std::memcmp(moved_hits, &aligned_hits, sizeof aligned_hits), 0) << where;

        std::memcpy(placed.rays + offset, &shadow, sizeof shadow);
        scene.occluded(shadow, valid);
        scene.occluded(*moved_rays, valid);
        ASSERT_EQ(std::memcmp(moved_rays, &shadow, sizeof shadow), 0) << where << " occluded";
    }
}

} // namespace

TEST(MisalignedPackets, AreTracedLikeAlignedOnesOnEveryIsa) {
    Soup s; // the unit square in z = 0
    s.add({0, 0, 0}, {1, 0, 0}, {1, 1, 0});
    s.add({0, 0, 0}, {1, 1, 0}, {0, 1, 0});
    const std::vector<Ray> rays = [] {
        std::vector<Ray> r;
        for (int i = 0; i < 64; ++i) // three quarters over the square, the rest beside it
            r.push_back(Ray::half_line({-0.25f + 1.5f * static_cast<float>(i) / 64.0f, 0.5f, 1.0f},
                                       {0, 0, -1}));
        return r;
    }();
    for (Isa isa : every_isa()) {
        const Scene scene = scene_for(s.view(), isa);
        for (std::size_t offset : {4, 12, 16, 20, 32, 36}) {
            const std::string where =
                std::string(isa_name(isa)) + ", offset " + std::to_string(offset);
            check_offset<4>(scene, rays, offset, where + ", W 4");
            check_offset<8>(scene, rays, offset, where + ", W 8");
            check_offset<16>(scene, rays, offset, where + ", W 16");
        }
    }
}
