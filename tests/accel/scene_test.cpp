// The Scene's contract at its boundary: what it copies, how it reports bad meshes (errors vs
// skipped and counted triangles, SceneOptions::strict), empty scenes, ISA choice (forced by
// option or KDPACK_ISA, clear errors), bad rays in packets, concurrent queries and builds.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "kdpack/error.hpp"
#include "kdpack/kdpack.hpp"
#include "scene_test_support.hpp"

namespace kdpack {
namespace {

using test::error_code_of;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// Two triangles: a unit square in z = 0 (prims 0 and 1).
struct Square {
    std::vector<float> positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    std::vector<std::uint32_t> indices = {0, 1, 2, 0, 2, 3};
};

const Ray kDown = Ray::half_line({0.25f, 0.75f, 1.0f}, {0, 0, -1}); // hits prim 1 at t = 1

template <int W>
void expect_packets_miss(const Scene& scene) {
    RayPacket<W> rays;
    HitPacket<W> hits;
    clear_hits(hits);
    int valid[W];
    for (int i = 0; i < W; ++i) {
        set_ray(rays, i, kDown);
        valid[i] = -1;
    }
    scene.intersect(rays, hits, valid);
    scene.occluded(rays, valid);
    for (int i = 0; i < W; ++i) {
        EXPECT_EQ(hits.prim_id[i], kInvalidPrim);
        EXPECT_EQ(rays.tfar[i], kInfinity);
    }
}

void expect_everything_misses(const Scene& scene) {
    Ray ray = kDown;
    Hit hit;
    EXPECT_FALSE(scene.intersect(ray, hit));
    EXPECT_FALSE(scene.occluded(kDown));
    expect_packets_miss<4>(scene);
    expect_packets_miss<8>(scene);
    expect_packets_miss<16>(scene);
    const std::vector<Ray> rays(37, kDown);
    std::vector<Hit> hits(rays.size());
    std::vector<std::uint8_t> occluded(rays.size(), 1);
    scene.intersect(rays, hits);
    scene.occluded(rays, occluded);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        EXPECT_FALSE(hits[i].valid());
        EXPECT_EQ(occluded[i], 0);
    }
}

TEST(Scene, EmptyScenesAreLegalAndEveryRayMisses) {
    const Scene defaulted;
    EXPECT_EQ(defaulted.isa(), Isa::scalar);
    expect_everything_misses(defaulted);

    const Scene empty(MeshView{});
    EXPECT_EQ(empty.report().triangles.input, 0u);
    EXPECT_TRUE(empty.bounds().empty());
    expect_everything_misses(empty);

    // Only degenerate triangles: a valid but empty scene.
    const std::vector<float> positions = {0, 0, 0, 1, 1, 1, 2, 2, 2, kNaN, 0, 0};
    const std::vector<std::uint32_t> indices = {0, 1, 2, 0, 1, 3};
    const Scene degenerate(positions, indices);
    EXPECT_EQ(degenerate.report().triangles.zero_area, 1u);
    EXPECT_EQ(degenerate.report().triangles.non_finite, 1u);
    EXPECT_EQ(degenerate.report().triangles.kept, 0u);
    expect_everything_misses(degenerate);
}

TEST(Scene, KeepsNoReferenceToTheCallersBuffers) {
    Scene scene;
    {
        Square square;
        scene = Scene(square.positions, square.indices);
        // Overwrite, then free, the caller's buffers.
        std::fill(square.positions.begin(), square.positions.end(), kNaN);
        std::fill(square.indices.begin(), square.indices.end(), 0xffffffffu);
    }
    Ray ray = kDown;
    Hit hit;
    ASSERT_TRUE(scene.intersect(ray, hit));
    EXPECT_EQ(hit.prim, 1u);
    EXPECT_EQ(hit.t, 1.0f);
    EXPECT_EQ(scene.report().triangles.kept, 2u);
}

// A moved-from Scene is the empty scene; a copy shares the tree and answers alike, and
// outlives the scene it was copied from.
TEST(Scene, MovedFromSceneIsEmpty) {
    const Square square;
    Scene original(square.positions, square.indices);
    const Scene copy = original;
    Scene moved = std::move(original);
    EXPECT_TRUE(original.bounds().empty()); // NOLINT(bugprone-use-after-move): the contract
    EXPECT_EQ(original.report().triangles.kept, 0u);
    EXPECT_EQ(original.report().nodes, 0u);
    expect_everything_misses(original);
    Scene assigned;
    assigned = std::move(moved);
    EXPECT_TRUE(moved.bounds().empty()); // NOLINT(bugprone-use-after-move): the contract
    expect_everything_misses(moved);
    for (const Scene* scene : {&copy, static_cast<const Scene*>(&assigned)}) {
        Ray ray = kDown;
        Hit hit;
        ASSERT_TRUE(scene->intersect(ray, hit));
        EXPECT_EQ(hit.prim, 1u);
        EXPECT_EQ(scene->report().triangles.kept, 2u);
    }
}

TEST(Scene, MalformedMeshesAreErrors) {
    Square square;
    std::string message;
    std::vector<std::uint32_t> bad_index = square.indices;
    bad_index[4] = 4; // 4 vertices: 0..3
    EXPECT_EQ(error_code_of([&] { const Scene scene(square.positions, bad_index); }, &message),
              ErrorCode::invalid_mesh);
    EXPECT_FALSE(message.empty());
    std::vector<std::uint32_t> partial = square.indices;
    partial.pop_back(); // 5 indices
    EXPECT_EQ(error_code_of([&] { const Scene scene(square.positions, partial); }),
              ErrorCode::invalid_mesh);
    std::vector<float> ragged = square.positions;
    ragged.pop_back(); // 11 floats
    EXPECT_EQ(error_code_of([&] { const Scene scene(ragged, square.indices); }),
              ErrorCode::invalid_mesh);
    // Also in strict mode, where the index check must come before reading vertices.
    SceneOptions strict;
    strict.strict = true;
    EXPECT_EQ(error_code_of([&] { const Scene scene(square.positions, bad_index, strict); }),
              ErrorCode::invalid_mesh);
    // Build options out of range.
    SceneOptions bad_options;
    bad_options.build.empty_bonus = 0.0f;
    EXPECT_EQ(
        error_code_of([&] { const Scene scene(square.positions, square.indices, bad_options); }),
        ErrorCode::invalid_argument);
}

TEST(Scene, NonFiniteVerticesAreSkippedOrStrictErrors) {
    Square square;
    // A third triangle with an infinite vertex, and a fourth with zero area.
    square.positions.insert(square.positions.end(),
                            {0.5f, std::numeric_limits<float>::infinity(), 0.0f, 2.0f, 2.0f, 2.0f});
    square.indices.insert(square.indices.end(), {0, 1, 4, 0, 0, 5});
    const Scene lenient(square.positions, square.indices);
    EXPECT_EQ(lenient.report().triangles.input, 4u);
    EXPECT_EQ(lenient.report().triangles.kept, 2u);
    EXPECT_EQ(lenient.report().triangles.non_finite, 1u);
    EXPECT_EQ(lenient.report().triangles.zero_area, 1u);
    Ray ray = kDown;
    Hit hit;
    ASSERT_TRUE(lenient.intersect(ray, hit));
    EXPECT_EQ(hit.prim, 1u);

    SceneOptions strict;
    strict.strict = true;
    std::string message;
    EXPECT_EQ(error_code_of([&] { const Scene scene(square.positions, square.indices, strict); },
                            &message),
              ErrorCode::invalid_mesh);
    EXPECT_NE(message.find("triangle 2"), std::string::npos) << message;
    // Zero-area triangles alone are not an error in strict mode: they cannot be hit.
    square.indices.erase(square.indices.begin() + 6, square.indices.begin() + 9);
    const Scene strict_ok(square.positions, square.indices, strict);
    EXPECT_EQ(strict_ok.report().triangles.zero_area, 1u);
}

/// Sets an environment variable for the lifetime of the object.
class ScopedEnv {
  public:
    ScopedEnv(const char* name, const char* value) : name_(name) {
        if (const char* old = std::getenv(name)) old_ = old;
        ::setenv(name, value, 1);
    }
    ~ScopedEnv() {
        if (old_.empty())
            ::unsetenv(name_);
        else
            ::setenv(name_, old_.c_str(), 1);
    }

  private:
    const char* name_;
    std::string old_;
};

TEST(Scene, IsaIsSelectedForcedOrAClearError) {
    const Square square;
    for (Isa isa : kAllIsas) {
        SceneOptions options;
        options.isa = isa;
        if (isa_supported(isa)) {
            const Scene scene(square.positions, square.indices, options);
            EXPECT_EQ(scene.isa(), isa);
            EXPECT_EQ(scene.stream_width(), isa_width(isa));
            Ray ray = kDown;
            Hit hit;
            EXPECT_TRUE(scene.intersect(ray, hit));
        } else {
            EXPECT_EQ(error_code_of(
                          [&] { const Scene scene(square.positions, square.indices, options); }),
                      ErrorCode::unsupported_isa);
        }
    }
    {
        ScopedEnv env("KDPACK_ISA", "sse4");
        const Scene scene(square.positions, square.indices);
        EXPECT_EQ(scene.isa(), Isa::sse4);
        SceneOptions forced;
        forced.isa = Isa::scalar; // the option wins over the environment
        EXPECT_EQ(Scene(square.positions, square.indices, forced).isa(), Isa::scalar);
    }
    {
        ScopedEnv env("KDPACK_ISA", "mmx");
        std::string message;
        EXPECT_EQ(
            error_code_of([&] { const Scene scene(square.positions, square.indices); }, &message),
            ErrorCode::unsupported_isa);
        EXPECT_NE(message.find("KDPACK_ISA=mmx"), std::string::npos) << message;
    }
    EXPECT_EQ(Scene(square.positions, square.indices).isa(), selected_isa());
    // An integer cast to Isa outside the enum is a bad argument, named as such.
    SceneOptions cast;
    cast.isa = static_cast<Isa>(7);
    std::string message;
    EXPECT_EQ(
        error_code_of([&] { const Scene scene(square.positions, square.indices, cast); }, &message),
        ErrorCode::invalid_argument);
    EXPECT_NE(message.find("ISA value 7 (not a kdpack::Isa)"), std::string::npos) << message;
}

TEST(Scene, BadRaysInPacketsMissAndLeaveTheirLanesAlone) {
    const Square square;
    const float inf = kInfinity;
    const Ray bad[] = {
        {{kNaN, 0.5f, 1.0f}, {0, 0, -1}, 0.0f, inf},    // NaN origin
        {{0.5f, 0.5f, 1.0f}, {0, inf, -1}, 0.0f, inf},  // infinite direction
        {{0.5f, 0.5f, 1.0f}, {0, 0, 0}, -inf, inf},     // zero direction (a point)
        {{0.5f, 0.5f, 1.0f}, {0, 0, -1}, 2.0f, 0.5f},   // empty window
        {{0.5f, 0.5f, 1.0f}, {0, 0, -1}, kNaN, inf},    // NaN tmin
        {{0.5f, 0.5f, 1.0f}, {kNaN, 0, -1}, 0.0f, inf}, // NaN direction
        {{inf, 0.5f, 1.0f}, {-1, 0, -1}, 0.0f, inf},    // infinite origin
        {{0.5f, 0.5f, 1.0f}, {0, 0, -1}, 0.0f, 0.5f},   // window ends before the square
    };
    for (Isa isa : test::runnable_isas()) {
        SCOPED_TRACE(isa_name(isa));
        const Scene scene = test::scene_with_isa(MeshView{square.positions, square.indices}, isa);
        RayPacket<16> rays;
        HitPacket<16> hits;
        clear_hits(hits);
        const int valid[16] = {-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1};
        for (int i = 0; i < 16; ++i)
            set_ray(rays, i, i % 2 == 0 ? bad[i / 2] : kDown); // good lanes between bad ones
        RayPacket<16> occluded = rays;
        scene.intersect(rays, hits, valid);
        scene.occluded(occluded, valid);
        for (int i = 0; i < 16; ++i) {
            if (i % 2 == 0) {
                EXPECT_EQ(hits.prim_id[i], kInvalidPrim) << "lane " << i;
                EXPECT_NE(occluded.tfar[i], -inf) << "lane " << i;
            } else {
                EXPECT_EQ(hits.prim_id[i], 1u) << "lane " << i;
                EXPECT_EQ(rays.tfar[i], 1.0f) << "lane " << i;
                EXPECT_EQ(occluded.tfar[i], -inf) << "lane " << i;
            }
        }
    }
}

TEST(Scene, ConcurrentQueriesGiveTheSerialResults) {
    const test::TestMesh mesh = test::random_soup(5000, 51);
    const Scene scene(mesh.view());
    const std::vector<Ray> rays = test::random_rays(scene.bounds(), 40000, 52);
    std::vector<Hit> serial(rays.size());
    scene.intersect(rays, serial);
    std::vector<Hit> streamed[2] = {std::vector<Hit>(rays.size()), std::vector<Hit>(rays.size())};
    std::vector<Hit> packets[2] = {std::vector<Hit>(rays.size()), std::vector<Hit>(rays.size())};
    const auto work = [&](int t) {
        scene.intersect(rays, streamed[t]);
        for (std::size_t base = 0; base + 8 <= rays.size(); base += 8) {
            RayPacket<8> p;
            HitPacket<8> h;
            clear_hits(h);
            const int valid[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
            for (int i = 0; i < 8; ++i)
                set_ray(p, i, rays[base + i]);
            scene.intersect(p, h, valid);
            for (int i = 0; i < 8; ++i)
                packets[t][base + i] = h.prim_id[i] == kInvalidPrim ? Hit{} : hit_at(p, h, i);
        }
    };
    std::thread a(work, 0), b(work, 1);
    a.join();
    b.join();
    std::size_t differences = 0, hits = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        hits += serial[i].valid();
        for (int t = 0; t < 2; ++t)
            differences += serial[i].t != streamed[t][i].t || serial[i].t != packets[t][i].t ||
                           serial[i].prim != streamed[t][i].prim;
    }
    EXPECT_EQ(differences, 0u);
    EXPECT_GT(hits, rays.size() / 20);
}

/// Threads that each build their own Scene and all query a shared one, single rays and
/// occlusion streams (the per-thread stream scratch serves both kinds): builds share no state
/// and queries give the serial answers. The builds are serial (build.threads = 1): `make tsan`
/// checks this test for races, and TSan cannot see the synchronisation inside Debian's
/// uninstrumented TBB.
TEST(Scene, ConcurrentBuildsAndOcclusionQueriesGiveTheSerialResults) {
    const test::TestMesh mesh = test::random_soup(3000, 53);
    SceneOptions serial;
    serial.build.threads = 1;
    const Scene shared(mesh.view(), serial);
    const std::vector<Ray> rays = test::random_rays(shared.bounds(), 5000, 54);
    std::vector<std::uint8_t> expected(rays.size());
    shared.occluded(rays, expected);
    constexpr int kThreads = 3;
    std::vector<std::uint8_t> occluded[kThreads];
    std::size_t nodes[kThreads] = {};
    std::size_t differences[kThreads] = {};
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
        threads.emplace_back([&, t] {
            const Scene own(mesh.view(), serial);
            nodes[t] = own.report().nodes;
            occluded[t].resize(rays.size());
            shared.occluded(rays, occluded[t]);
            for (const Ray& ray : rays) {
                Ray a = ray, b = ray;
                Hit from_own, from_shared;
                differences[t] += own.intersect(a, from_own) != shared.intersect(b, from_shared) ||
                                  from_own.t != from_shared.t || from_own.prim != from_shared.prim;
            }
        });
    for (std::thread& thread : threads)
        thread.join();
    for (int t = 0; t < kThreads; ++t) {
        EXPECT_EQ(occluded[t], expected) << "thread " << t;
        EXPECT_EQ(nodes[t], shared.report().nodes) << "thread " << t;
        EXPECT_EQ(differences[t], 0u) << "thread " << t;
    }
    EXPECT_GT(std::count(expected.begin(), expected.end(), 1), 100);
}

} // namespace
} // namespace kdpack
