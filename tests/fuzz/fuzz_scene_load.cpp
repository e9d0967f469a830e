// libFuzzer target: bytes -> the saved-tree reader (what Scene::load runs on a file) -> when it
// accepts them, a Scene over the tree -> rays through every query form. Aborts on any
// exception other than the reader's documented kdpack::Error (invalid_file, out_of_memory),
// and on a hit that is not one of the tree's triangles at a finite t inside the ray's window;
// ASan and UBSan catch any read outside the arrays.
//
// Each input is read twice: as it is, and with its last 8 bytes replaced by the right
// checksum. Nearly every mutation breaks the checksum, so without the resealed copy the
// fuzzer would only exercise the checks in front of it; with it, it reaches the content checks
// that must keep a consistently sealed but hostile file from sending a traversal out of
// bounds. Seeds: files saved from small meshes (tests/fuzz/make_corpus.py says how).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <unordered_set>
#include <vector>

#include "kd_tree_io.hpp"
#include "kdpack/error.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/scene.hpp"
#include "scene_state.hpp"

namespace {

using namespace kdpack;

[[noreturn]] void fail(const char* what, std::uint32_t prim, float t) {
    std::fprintf(stderr, "fuzz_scene_load: %s (prim %u, t %a)\n", what, prim, t);
    std::abort();
}

/// Rays through the tree's box: from points around it towards its centre and its corners,
/// and axis-parallel lines through the centre (rays in split planes are likely there).
std::vector<Ray> rays_for(const Box3& box) {
    std::vector<Ray> rays;
    if (box.empty()) {
        rays.push_back(Ray::half_line({0, 0, 0}, {1, 0.5f, 0.25f}));
        return rays;
    }
    const Point3 c = box.center();
    const Vec3 d = box.diagonal();
    const float r = std::fmax(std::fmax(d.x, d.y), d.z) + 1.0f;
    for (int i = 0; i < 26; ++i) {
        const Vec3 offset{static_cast<float>(i % 3) - 1.0f, static_cast<float>(i / 3 % 3) - 1.0f,
                          static_cast<float>(i / 9 % 3) - 1.0f};
        const Point3 eye = c + offset * r + Vec3{0.013f, 0.007f, 0.003f} * r;
        const Point3 corner{i & 1 ? box.hi.x : box.lo.x, i & 2 ? box.hi.y : box.lo.y,
                            i & 4 ? box.hi.z : box.lo.z};
        rays.push_back(Ray::half_line(eye, c - eye));
        rays.push_back(Ray::half_line(eye, corner - eye));
    }
    for (int axis = 0; axis < 3; ++axis) {
        Vec3 dir{0, 0, 0};
        dir[axis] = 1.0f;
        rays.push_back(Ray::line(c, dir));
    }
    return rays;
}

void trace(const Scene& scene, const std::unordered_set<std::uint32_t>& prims) {
    const std::vector<Ray> rays = rays_for(scene.bounds());
    const auto check = [&](const Ray& ray, std::uint32_t prim, float t) {
        if (prims.count(prim) == 0) fail("hit a primitive the tree does not hold", prim, t);
        if (!std::isfinite(t) || !ray.contains(t)) fail("hit outside the ray's window", prim, t);
    };
    for (const Ray& ray : rays) {
        Ray traced = ray;
        Hit hit;
        if (scene.intersect(traced, hit)) check(ray, hit.prim, hit.t);
        static_cast<void>(scene.occluded(ray));
    }
    std::vector<Hit> hits(rays.size());
    std::vector<std::uint8_t> occluded(rays.size());
    scene.intersect(rays, hits);
    scene.occluded(rays, occluded);
    for (std::size_t i = 0; i < rays.size(); ++i)
        if (hits[i].valid()) check(rays[i], hits[i].prim, hits[i].t);

    constexpr int W = 16;
    std::vector<RayPacket<W>> packets((rays.size() + W - 1) / W);
    std::vector<HitPacket<W>> packet_hits(packets.size());
    std::vector<int> valid(packets.size() * W, 0);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        set_ray(packets[i / W], static_cast<int>(i % W), rays[i]);
        valid[i] = -1;
    }
    for (auto& h : packet_hits)
        clear_hits(h);
    std::vector<RayPacket<W>> occlusion = packets;
    scene.intersect(std::span(packets), std::span(packet_hits), valid);
    scene.occluded(std::span(occlusion), valid);
    for (std::size_t m = 0; m < packets.size(); ++m) {
        RayPacket<W> one = occlusion[m];
        scene.occluded(one, std::span<const int, W>(valid.data() + m * W, W));
        for (int i = 0; i < W; ++i)
            if (packet_hits[m].prim_id[i] != kInvalidPrim)
                check(rays[m * W + i], packet_hits[m].prim_id[i], packets[m].tfar[i]);
    }
}

void load(std::span<const std::byte> bytes) {
    detail::SavedTree saved;
    try {
        saved = detail::load_kd_tree(bytes);
    } catch (const Error& e) {
        if (e.code() != ErrorCode::invalid_file && e.code() != ErrorCode::out_of_memory) {
            std::fprintf(stderr, "fuzz_scene_load: unexpected error %s\n", e.what());
            std::abort();
        }
        return;
    }
    std::unordered_set<std::uint32_t> prims;
    for (const KdTriangle& t : saved.tree.triangles())
        prims.insert(t.terms.prim);
    trace(
        detail::SceneAccess::make(detail::make_scene_state(std::move(saved.tree), selected_isa())),
        prims);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
    load(bytes);
    if (size < detail::saved::kChecksumSize) return 0;
    std::vector<std::byte> sealed(bytes.begin(), bytes.end());
    const std::uint64_t checksum = detail::saved_checksum(sealed);
    std::memcpy(sealed.data() + size - sizeof checksum, &checksum, sizeof checksum);
    if (sealed != std::vector<std::byte>(bytes.begin(), bytes.end())) load(sealed);
    return 0;
}
