// kdpack::RayPacket<W> / HitPacket<W> are byte-compatible with Embree 3's RTCRayW / RTCHitW:
// the offsets are pinned at compile time, and at run time a packet's bytes handed to
// rtcIntersect8 give the same hits as kdpack's own 8-wide kernel.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <span>
#include <type_traits>
#include <vector>

#include <embree3/rtcore.h>
#include <embree3/rtcore_ray.h>

#include "kdpack/kernels.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/triangle_accel.hpp"

using namespace kdpack;

namespace {

static_assert(RTC_MAX_INSTANCE_LEVEL_COUNT == 1, "HitPacket mirrors one instance level");

#define KDPACK_SAME_FIELD(ours, theirs, a, b)                                                      \
    static_assert(offsetof(ours, a) == offsetof(theirs, b), #a " vs " #b)

template <class Ours, class Theirs>
constexpr bool same_size_and_alignment() {
    return sizeof(Ours) == sizeof(Theirs) && alignof(Ours) == alignof(Theirs);
}

// One expansion per width: the fields are listed once, compared for 4, 8 and 16.
#define KDPACK_CHECK_RAY_LAYOUT(W)                                                                 \
    static_assert(same_size_and_alignment<RayPacket<W>, RTCRay##W>());                             \
    KDPACK_SAME_FIELD(RayPacket<W>, RTCRay##W, org_x, org_x);                                      \
    KDPACK_SAME_FIELD(RayPacket<W>, RTCRay##W, org_y, org_y);                                      \
    KDPACK_SAME_FIELD(RayPacket<W>, RTCRay##W, org_z, org_z);                                      \
    KDPACK_SAME_FIELD(RayPacket<W>, RTCRay##W, tnear, tnear);                                      \
    KDPACK_SAME_FIELD(RayPacket<W>, RTCRay##W, dir_x, dir_x);                                      \
    KDPACK_SAME_FIELD(RayPacket<W>, RTCRay##W, dir_y, dir_y);                                      \
    KDPACK_SAME_FIELD(RayPacket<W>, RTCRay##W, dir_z, dir_z);                                      \
    KDPACK_SAME_FIELD(RayPacket<W>, RTCRay##W, time, time);                                        \
    KDPACK_SAME_FIELD(RayPacket<W>, RTCRay##W, tfar, tfar);                                        \
    KDPACK_SAME_FIELD(RayPacket<W>, RTCRay##W, mask, mask);                                        \
    KDPACK_SAME_FIELD(RayPacket<W>, RTCRay##W, id, id);                                            \
    KDPACK_SAME_FIELD(RayPacket<W>, RTCRay##W, flags, flags);                                      \
    static_assert(same_size_and_alignment<HitPacket<W>, RTCHit##W>());                             \
    KDPACK_SAME_FIELD(HitPacket<W>, RTCHit##W, Ng_x, Ng_x);                                        \
    KDPACK_SAME_FIELD(HitPacket<W>, RTCHit##W, Ng_y, Ng_y);                                        \
    KDPACK_SAME_FIELD(HitPacket<W>, RTCHit##W, Ng_z, Ng_z);                                        \
    KDPACK_SAME_FIELD(HitPacket<W>, RTCHit##W, u, u);                                              \
    KDPACK_SAME_FIELD(HitPacket<W>, RTCHit##W, v, v);                                              \
    KDPACK_SAME_FIELD(HitPacket<W>, RTCHit##W, prim_id, primID);                                   \
    KDPACK_SAME_FIELD(HitPacket<W>, RTCHit##W, geom_id, geomID);                                   \
    KDPACK_SAME_FIELD(HitPacket<W>, RTCHit##W, inst_id, instID)

KDPACK_CHECK_RAY_LAYOUT(4);
KDPACK_CHECK_RAY_LAYOUT(8);
KDPACK_CHECK_RAY_LAYOUT(16);
#undef KDPACK_CHECK_RAY_LAYOUT
#undef KDPACK_SAME_FIELD

// Ray and hit packet back to back, as RTCRayHit8 places them.
struct RayHit8 {
    RayPacket<8> ray;
    HitPacket<8> hit;
};
static_assert(sizeof(RayHit8) == sizeof(RTCRayHit8));
static_assert(offsetof(RayHit8, hit) == offsetof(RTCRayHit8, hit));

// A 16 x 16 height field of 512 triangles over [0, 16]^2 (no overlaps: one hit per ray).
struct Terrain {
    std::vector<float> positions;
    std::vector<std::uint32_t> indices;
};

Terrain make_terrain() {
    Terrain t;
    constexpr int n = 16;
    for (int y = 0; y <= n; ++y)
        for (int x = 0; x <= n; ++x) {
            t.positions.push_back(static_cast<float>(x));
            t.positions.push_back(static_cast<float>(y));
            t.positions.push_back(0.3f * std::sin(0.7f * x) * std::cos(0.5f * y));
        }
    for (std::uint32_t y = 0; y < n; ++y)
        for (std::uint32_t x = 0; x < n; ++x) {
            const std::uint32_t v = y * (n + 1) + x;
            t.indices.insert(t.indices.end(), {v, v + 1, v + n + 2, v, v + n + 2, v + n + 1});
        }
    t.positions.push_back(0.0f); // Embree reads vertices with 16-byte loads: pad by one float
    return t;
}

} // namespace

TEST(PacketLayout, EmbreeTracesKdpackPacketsLikeKdpack) {
    if (!isa_supported(Isa::avx2)) GTEST_SKIP() << "needs AVX2 for kdpack's 8-wide kernel";
    const Terrain terrain = make_terrain();
    const std::size_t vertex_count = (terrain.positions.size() - 1) / 3;

    RTCDevice device = rtcNewDevice("threads=1,set_affinity=0");
    ASSERT_NE(device, nullptr);
    RTCScene scene = rtcNewScene(device);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                               terrain.positions.data(), 0, 3 * sizeof(float), vertex_count);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                               terrain.indices.data(), 0, 3 * sizeof(std::uint32_t),
                               terrain.indices.size() / 3);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene);

    // The view leaves out Embree's padding float (precompute_mesh checks positions % 3).
    const std::vector<PrecomputedTriangle> tris = precompute_mesh(
        {std::span(terrain.positions).first(3 * vertex_count), terrain.indices}, nullptr);
    ASSERT_EQ(tris.size(), terrain.indices.size() / 3);

    const KernelTable<8>& table = kernels<8>(Isa::avx2);
    int compared = 0;
    for (int p = 0; p < 64; ++p) {
        alignas(64) RayHit8 ours;
        for (int i = 0; i < 8; ++i) {
            const float x = 0.37f + 0.23f * static_cast<float>(p) + 0.011f * i;
            const float y = 0.51f + 0.031f * static_cast<float>(p * 8 + i);
            set_ray(ours.ray, i,
                    Ray::half_line({x, std::fmod(y, 16.0f), 5.0f}, {0.01f * i, -0.02f, -1.0f}));
            ours.ray.time[i] = 0.0f;
            ours.ray.mask[i] = ~0u;
            ours.ray.id[i] = static_cast<std::uint32_t>(i);
            ours.ray.flags[i] = 0;
        }
        clear_hits(ours.hit);
        ours.ray.tfar[7] = 1.0f; // a segment that ends above the terrain: a miss for both

        alignas(64) RTCRayHit8 theirs;
        static_assert(std::is_trivially_copyable_v<RayHit8>);
        std::memcpy(&theirs, &ours, sizeof theirs);
        alignas(32) int valid[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        rtcIntersect8(valid, scene, &context, &theirs);
        RayHit8 from_embree;
        std::memcpy(&from_embree, &theirs, sizeof from_embree);

        table.intersect_packet_triangles(ours.ray, ours.hit, 0xffu, tris);
        for (int i = 0; i < 8; ++i) {
            EXPECT_EQ(ours.hit.prim_id[i], from_embree.hit.prim_id[i]) << "packet " << p;
            if (ours.hit.prim_id[i] == kInvalidPrim) continue;
            EXPECT_EQ(from_embree.hit.geom_id[i], ours.hit.geom_id[i]);
            EXPECT_EQ(from_embree.hit.inst_id[i], ours.hit.inst_id[i]);
            EXPECT_NEAR(ours.ray.tfar[i], from_embree.ray.tfar[i], 1e-5f);
            EXPECT_NEAR(ours.hit.u[i], from_embree.hit.u[i], 1e-4f);
            EXPECT_NEAR(ours.hit.v[i], from_embree.hit.v[i], 1e-4f);
            ++compared;
        }
        EXPECT_EQ(from_embree.hit.prim_id[7], kInvalidPrim);
    }
    EXPECT_GT(compared, 400);
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
}
