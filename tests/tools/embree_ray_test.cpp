// sanitize_for_embree() and the FTZ/DAZ helper: no Embree needed.
#include <gtest/gtest.h>

#include <limits>
#include <thread>

#include "kdpack_tools/embree_ray.hpp"
#include "kdpack_tools/fp_mode.hpp"

namespace kdpack::tools {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool is_dead(const Ray& r) {
    return r.origin == Point3{0, 0, 0} && r.direction == Vec3{0, 0, 1} && r.tmin == 1.0f &&
           r.tmax == 0.0f;
}

TEST(SanitizeForEmbree, LeavesGoodRaysAlone) {
    for (Ray r : {Ray::half_line({1, 2, 3}, {0, 0, 1}), Ray::segment({0, 0, 0}, {1e18f, 0, 0}),
                  Ray{{1, 1, 1}, {0, 0, 0}, 0.0f, 1.0f},    // zero direction: Embree misses
                  Ray{{1, 1, 1}, {1, 0, 0}, 5.0f, 1.0f}}) { // empty window: Embree misses
        const Ray before = r;
        EXPECT_FALSE(sanitize_for_embree(r));
        EXPECT_EQ(r.origin, before.origin);
        EXPECT_EQ(r.direction, before.direction);
        EXPECT_EQ(r.tmin, before.tmin);
        EXPECT_EQ(r.tmax, before.tmax);
    }
}

TEST(SanitizeForEmbree, UntraceableRaysBecomeTheDeadRay) {
    const float bad_values[] = {kNaN, kInfinity, -kInfinity, 1.9e18f, -3e30f};
    for (const float bad : bad_values) {
        for (int field = 0; field < 6; ++field) {
            Ray r = Ray::half_line({1, 2, 3}, {0, 1, 0});
            if (field < 3)
                r.origin[field] = bad;
            else
                r.direction[field - 3] = bad;
            EXPECT_TRUE(sanitize_for_embree(r)) << bad << " in field " << field;
            EXPECT_TRUE(is_dead(r)) << bad << " in field " << field;
        }
    }
    Ray nan_tmin{{0, 0, 0}, {1, 0, 0}, kNaN, 1.0f};
    Ray nan_tmax{{0, 0, 0}, {1, 0, 0}, 0.0f, kNaN};
    EXPECT_TRUE(sanitize_for_embree(nan_tmin) && is_dead(nan_tmin));
    EXPECT_TRUE(sanitize_for_embree(nan_tmax) && is_dead(nan_tmax));
    // The dead ray's window is empty and its tfar is not Embree's occlusion mark (-inf).
    Ray dead = nan_tmax;
    EXPECT_FALSE(dead.contains(0.5f));
    EXPECT_NE(dead.tmax, -kInfinity);
    EXPECT_FALSE(sanitize_for_embree(dead)); // idempotent
}

TEST(SanitizeForEmbree, NegativeTminIsClampedToZero) {
    Ray line = Ray::line({0, 0, 0}, {1, 0, 0});
    EXPECT_TRUE(sanitize_for_embree(line));
    EXPECT_EQ(line.tmin, 0.0f);
    EXPECT_EQ(line.tmax, kInfinity);
    EXPECT_EQ(line.direction, (Vec3{1, 0, 0}));
}

TEST(FpMode, EnableFtzDazSetsBothInTheCallingThreadOnly) {
    std::thread([] {
        enable_ftz_daz();
        EXPECT_TRUE(ftz_daz_enabled());
        volatile float tiny = 1e-39f; // a denormal input reads as zero under DAZ
        EXPECT_EQ(tiny * 1.0f, 0.0f);
    }).join();
    std::thread([] { EXPECT_FALSE(ftz_daz_enabled()); }).join(); // new threads start without
}

} // namespace
} // namespace kdpack::tools
