// The agreement check of kdpack-bench: what counts as a mismatch, a tie, and a failed run.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "agreement.hpp"

namespace kdpack::bench {
namespace {

std::vector<Ray> unit_rays(std::size_t n) {
    return std::vector<Ray>(n, Ray::half_line({0, 0, 0}, {0, 0, 1}));
}

/// Hits of geometry 0 with the normal +z.
TraceResults hits(std::vector<float> t, std::vector<std::uint32_t> prim) {
    TraceResults r(t.size());
    for (std::size_t i = 0; i < t.size(); ++i)
        r.set_closest(i, prim[i] != kInvalidPrim, Hit{t[i], 0.0f, 0.0f, prim[i], 0, {0, 0, 1}});
    r.t = std::move(t);
    r.prim = std::move(prim);
    return r;
}

TEST(Agreement, IdenticalAnswersAgreeExactly) {
    const auto rays = unit_rays(3);
    const TraceResults a = hits({1.0f, kInfinity, 2.5f}, {7, kInvalidPrim, 3});
    const Agreement g = compare(rays, a, a, true, {});
    EXPECT_EQ(g.rays, 3u);
    EXPECT_EQ(g.hit_mismatch, 0u);
    EXPECT_EQ(g.prim_mismatch, 0u);
    EXPECT_EQ(g.prim_ties, 0u);
    EXPECT_EQ(g.max_rel_t_err, 0.0);
    EXPECT_EQ(g.geom_mismatch, 0u);
    EXPECT_EQ(g.max_ng_err, 0.0);
    EXPECT_TRUE(g.passes());
}

TEST(Agreement, SamePrimOfAnotherGeometryIsAGeomMismatch) {
    const auto rays = unit_rays(2);
    const TraceResults a = hits({1.0f, 2.0f}, {4, 5});
    TraceResults b = a;
    b.geom[1] = 3;
    const Agreement g = compare(rays, a, b, true, {});
    EXPECT_EQ(g.geom_mismatch, 1u);
    EXPECT_EQ(g.prim_mismatch, 0u);
    EXPECT_EQ(g.mismatch_fraction(), 0.5);
    EXPECT_FALSE(g.passes());
}

TEST(Agreement, NormalErrorIsTheDistanceOfTheUnitNormals) {
    const auto rays = unit_rays(3);
    const TraceResults a = hits({1.0f, 2.0f, 3.0f}, {4, 5, 6});
    TraceResults b = a;
    b.ng[0] = {0, 0, 7};         // the same direction, another length
    b.ng[1] = {0, 0.001f, 2.0f}; // about 5e-4 radians off
    TraceResults zero = a;
    zero.ng[2] = {};
    const Agreement g = compare(rays, a, b, true, {});
    EXPECT_NEAR(g.max_ng_err, 5e-4, 1e-6);
    EXPECT_TRUE(g.passes()); // reported, not a failure
    EXPECT_EQ(compare(rays, a, zero, true, {}).max_ng_err, INFINITY);
}

TEST(Agreement, HitAgainstMissIsAHitMismatchInBothDirections) {
    const auto rays = unit_rays(2);
    const TraceResults a = hits({1.0f, kInfinity}, {1, kInvalidPrim});
    const TraceResults b = hits({kInfinity, 4.0f}, {kInvalidPrim, 2});
    const Agreement g = compare(rays, a, b, true, {});
    EXPECT_EQ(g.hit_mismatch, 2u);
    EXPECT_EQ(g.prim_mismatch, 0u);
    EXPECT_EQ(g.examples, (std::vector<std::size_t>{0, 1}));
}

TEST(Agreement, OtherPrimAtTheSameDistanceIsATie) {
    const auto rays = unit_rays(1);
    const Agreement g =
        compare(rays, hits({10.0f}, {1}), hits({10.0005f}, {2}), true, Tolerance{1e-4, 0.0});
    EXPECT_EQ(g.prim_ties, 1u);
    EXPECT_EQ(g.prim_mismatch, 0u);
    EXPECT_NEAR(g.max_rel_t_err, 5e-5, 1e-6);
}

TEST(Agreement, OtherPrimFartherThanTheToleranceIsAPrimMismatch) {
    const auto rays = unit_rays(1);
    const Agreement g =
        compare(rays, hits({10.0f}, {1}), hits({10.01f}, {2}), true, Tolerance{1e-4, 0.0});
    EXPECT_EQ(g.prim_mismatch, 1u);
    EXPECT_EQ(g.prim_ties, 0u);
    EXPECT_EQ(g.max_rel_t_err, 0.0) << "mismatches do not enter the t error";
}

TEST(Agreement, AbsoluteToleranceIsALengthDividedByTheDirectionLength) {
    // t = 0.001 vs 0.0015 along a direction of length 2: distance 0.001 apart.
    std::vector<Ray> rays = {Ray::half_line({0, 0, 0}, {0, 0, 2})};
    const TraceResults a = hits({0.001f}, {1}), b = hits({0.0015f}, {2});
    EXPECT_EQ(compare(rays, a, b, true, Tolerance{1e-4, 0.002}).prim_ties, 1u);
    EXPECT_EQ(compare(rays, a, b, true, Tolerance{1e-4, 0.0005}).prim_mismatch, 1u);
}

TEST(Agreement, SamePrimDifferentDistanceOnlyRaisesTheError) {
    const auto rays = unit_rays(1);
    const Agreement g = compare(rays, hits({4.0f}, {5}), hits({4.004f}, {5}), true, {});
    EXPECT_EQ(g.prim_mismatch + g.hit_mismatch + g.prim_ties, 0u);
    EXPECT_NEAR(g.max_rel_t_err, 1e-3, 1e-5);
}

TEST(Agreement, NanDistanceIsAnInfiniteError) {
    const auto rays = unit_rays(1);
    const Agreement g = compare(rays, hits({4.0f}, {5}), hits({NAN}, {5}), true, {});
    EXPECT_TRUE(std::isinf(g.max_rel_t_err));
}

TEST(Agreement, OcclusionComparesOnlyOccludedOrNot) {
    const auto rays = unit_rays(3);
    const TraceResults a = hits({kInfinity, kInfinity, kInfinity},
                                {TraceResults::kOccluded, kInvalidPrim, TraceResults::kOccluded});
    TraceResults b = a;
    b.prim[2] = kInvalidPrim;
    const Agreement g = compare(rays, a, b, false, {});
    EXPECT_EQ(g.hit_mismatch, 1u);
    EXPECT_EQ(g.prim_mismatch, 0u);
}

TEST(Agreement, LimitIsAFractionOfAllRays) {
    const auto rays = unit_rays(10000);
    TraceResults a(10000), b(10000);
    b.prim[17] = 3; // one ray of 10^4: exactly the 0.01 % limit
    EXPECT_TRUE(compare(rays, a, b, true, {}).passes(1e-4));
    b.prim[18] = 3;
    const Agreement two = compare(rays, a, b, true, {});
    EXPECT_DOUBLE_EQ(two.mismatch_fraction(), 2e-4);
    EXPECT_FALSE(two.passes(1e-4));
}

TEST(Agreement, ExamplesAreCapped) {
    const auto rays = unit_rays(100);
    TraceResults a(100), b(100);
    for (auto& p : b.prim)
        p = 1;
    const Agreement g = compare(rays, a, b, true, {});
    EXPECT_EQ(g.hit_mismatch, 100u);
    EXPECT_EQ(g.examples.size(), 8u);
}

TEST(Agreement, MergeWorstKeepsTheLargestOfEachCount) {
    Agreement a, b;
    a.rays = b.rays = 10;
    a.hit_mismatch = 3, a.prim_ties = 1, a.max_rel_t_err = 1e-6;
    b.prim_mismatch = 2, b.prim_ties = 4, b.max_rel_t_err = 1e-7;
    a.merge_worst(b);
    EXPECT_EQ(a.hit_mismatch, 3u);
    EXPECT_EQ(a.prim_mismatch, 2u);
    EXPECT_EQ(a.prim_ties, 4u);
    EXPECT_EQ(a.max_rel_t_err, 1e-6);
}

} // namespace
} // namespace kdpack::bench
