// Ray streams: Scene::intersect/occluded over spans give, for every ray, exactly what the
// single-ray queries give, in input order, whatever the order and mix of the input: shuffled
// mixed-direction rays of length 0, 1, W-1, W+1 and a few chunks for every ISA, and 10^6 rays
// for the default ISA.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "kdpack/error.hpp"
#include "kdpack/scene.hpp"
#include "scene_test_support.hpp"

namespace kdpack {
namespace {

using test::BruteForce;

/// Mixed rays (outside, inside, axis-parallel, lines, windows) plus a few bad ones, shuffled.
std::vector<Ray> shuffled_rays(const Box3& box, std::size_t count, std::uint32_t seed) {
    std::vector<Ray> rays = test::random_rays(box, count, seed);
    for (std::size_t i = 7; i < rays.size(); i += 101)
        test::spoil(rays[i], i);
    std::mt19937 rng(seed);
    std::shuffle(rays.begin(), rays.end(), rng);
    return rays;
}

/// Streams `rays` through `scene` and compares every result with the single-ray queries.
/// Returns the number of hits, so callers can check the comparison was not vacuous.
std::size_t expect_stream_matches(const Scene& scene, const BruteForce& reference,
                                  const std::vector<Ray>& rays, const std::string& label) {
    std::vector<Hit> hits(rays.size(), Hit{123.0f, 0.5f, 0.5f, 77u}); // overwritten
    std::vector<std::uint8_t> occluded(rays.size(), 2);               // overwritten
    scene.intersect(rays, hits);
    scene.occluded(rays, occluded);
    std::size_t failures = 0, hit_count = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        Ray ray = rays[i];
        Hit expected;
        scene.intersect(ray, expected);
        const bool expected_occluded = scene.occluded(rays[i]);
        hit_count += expected.valid();
        const bool ok =
            test::same_closest_hit(reference, rays[i], hits[i], expected) &&
            occluded[i] == (expected_occluded ? 1 : 0) &&
            (hits[i].valid() || (hits[i].t == kInfinity && hits[i].u == 0.0f && hits[i].v == 0.0f));
        if (!ok && failures++ < 5)
            ADD_FAILURE() << label << " ray " << i << ": stream t=" << hits[i].t
                          << " prim=" << hits[i].prim << " occluded=" << int{occluded[i]}
                          << ", single t=" << expected.t << " prim=" << expected.prim
                          << " occluded=" << expected_occluded;
    }
    EXPECT_EQ(failures, 0u) << label << ": " << failures << " of " << rays.size() << " rays";
    return hit_count;
}

TEST(Stream, ResultsInInputOrderForEveryLengthAndIsa) {
    const test::TestMesh mesh = test::random_soup(3000, 41);
    const BruteForce reference(mesh.view());
    for (Isa isa : test::runnable_isas()) {
        const Scene scene = test::scene_with_isa(mesh.view(), isa);
        const std::size_t w = static_cast<std::size_t>(scene.stream_width());
        for (std::size_t length :
             {std::size_t{0}, std::size_t{1}, w - 1, w + 1, 3 * w + 5, std::size_t{9000}}) {
            const std::string label =
                std::string(isa_name(isa)) + " length " + std::to_string(length);
            SCOPED_TRACE(label);
            const std::vector<Ray> rays = shuffled_rays(scene.bounds(), length, 5 + length);
            const std::size_t hits = expect_stream_matches(scene, reference, rays, label);
            if (length >= 1000) {
                EXPECT_GT(hits, length / 20);
            }
        }
    }
}

TEST(Stream, AMillionShuffledRays) {
    const test::TestMesh mesh = test::icosphere(4);
    const BruteForce reference(mesh.view());
    const Scene scene(mesh.view());
    const std::vector<Ray> rays = shuffled_rays(scene.bounds(), 1000000, 42);
    const std::size_t hits = expect_stream_matches(scene, reference, rays, "10^6 rays");
    EXPECT_GT(hits, rays.size() / 4);
}

TEST(Stream, SizeMismatchIsAnError) {
    const test::TestMesh mesh = test::icosphere(1);
    const Scene scene(mesh.view());
    std::vector<Ray> rays(5);
    std::vector<Hit> hits(4);
    std::vector<std::uint8_t> occluded(6);
    try {
        scene.intersect(rays, hits);
        FAIL() << "expected kdpack::Error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_argument);
    }
    EXPECT_THROW(scene.occluded(rays, occluded), Error);
}

} // namespace
} // namespace kdpack
