// Scene: construction (ISA choice, strict validation, kd-tree build), single-ray, packet and
// group queries, and the choice of packet tracer per width. Streams are in stream.cpp.
#include "kdpack/scene.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <string>
#include <utility>

#include "kd_build_tree.hpp"
#include "kd_tree_io.hpp"
#include "kdpack/error.hpp"
#include "scene_state.hpp"

namespace kdpack {
namespace detail {
namespace {

/// The scalar fallback: the single-ray traversal, lane by lane. A lane with a valid prim_id
/// takes only hits strictly before its tfar, as the SIMD kernels do (kdpack/packet.hpp).
template <bool AnyHit, bool Count, int W>
std::uint32_t trace_lanes(const KdTree& tree, RayPacket<W>& rays, HitPacket<W>* hits,
                          std::uint32_t valid, TraversalStats* stats) {
    std::uint32_t result = 0;
    for (std::uint32_t bits = valid; bits != 0; bits &= bits - 1) {
        const int i = std::countr_zero(bits);
        Ray ray = ray_at(rays, i);
        bool hit;
        if constexpr (AnyHit) {
            hit = Count ? tree.occluded(ray, *stats) : tree.occluded(ray);
        } else {
            if (hits->prim_id[i] != kInvalidPrim) ray.tmax = std::nextafter(ray.tmax, -kInfinity);
            Hit found;
            hit = Count ? tree.intersect(ray, found, *stats) : tree.intersect(ray, found);
            if (hit) set_hit(rays, *hits, i, found);
        }
        if (hit) result |= 1u << i;
    }
    return result;
}

/// A TraceGroup that traces the packets one by one with `TracePacket`.
template <auto TracePacket, int W>
void trace_one_by_one(const KdTree& tree, RayPacket<W>* rays, HitPacket<W>* hits,
                      const std::uint32_t* valid, int count, std::uint32_t* result,
                      TraversalStats* stats) {
    for (int m = 0; m < count; ++m)
        result[m] = TracePacket(tree, rays[m], hits ? &hits[m] : nullptr, valid[m], stats);
}

template <int W>
constexpr PacketTracer<W> scalar_tracer() {
    return {Isa::scalar,
            &trace_lanes<false, false, W>,
            &trace_lanes<true, false, W>,
            &trace_lanes<false, true, W>,
            &trace_lanes<true, true, W>,
            &trace_one_by_one<&trace_lanes<false, false, W>, W>,
            &trace_one_by_one<&trace_lanes<true, false, W>, W>,
            &trace_one_by_one<&trace_lanes<false, true, W>, W>,
            &trace_one_by_one<&trace_lanes<true, true, W>, W>};
}

template <int W>
inline constexpr PacketTracer<W> kScalarTracer = scalar_tracer<W>();

/// The tracers of a SIMD ISA (isa_tracers<I> for the Isa value `isa`).
const IsaTracers& tracers_of(Isa isa) {
    switch (isa) {
    case Isa::sse4:
        return isa_tracers<Isa::sse4>();
    case Isa::avx2:
        return isa_tracers<Isa::avx2>();
    default:
        return isa_tracers<Isa::avx512>();
    }
}

} // namespace

template <int W>
const PacketTracer<W>& packet_tracer(Isa isa) {
    // The widest ISA at or below `isa` whose register packets divide W.
    for (int i = static_cast<int>(isa); i > static_cast<int>(Isa::scalar); --i)
        if (const PacketTracer<W>* t = tracers_of(static_cast<Isa>(i)).get<W>()) return *t;
    return kScalarTracer<W>;
}

template const PacketTracer<4>& packet_tracer<4>(Isa);
template const PacketTracer<8>& packet_tracer<8>(Isa);
template const PacketTracer<16>& packet_tracer<16>(Isa);

} // namespace detail

namespace {

/// SceneOptions::strict: a triangle that cannot be traced because of its coordinates (a
/// NaN/Inf vertex, or finite coordinates so close to FLT_MAX that its precomputed terms
/// overflow) is an error. Buffer lengths and index ranges are left to KdTree::build, which
/// reports them; zero-area triangles are legal (they can never be hit).
void reject_untraceable(const MeshView& mesh) {
    const std::size_t vertices = mesh.vertex_count();
    const auto fail = [](std::size_t tri, const std::string& why) {
        throw Error(ErrorCode::invalid_mesh,
                    "triangle " + std::to_string(tri) + " " + why + " (SceneOptions::strict)");
    };
    for (std::size_t tri = 0; tri < mesh.triangle_count(); ++tri) {
        bool in_range = true;
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t v = mesh.indices[3 * tri + c];
            in_range = in_range && v < vertices;
            if (v >= vertices || is_finite(mesh.vertex(v))) continue;
            fail(tri, "has a non-finite coordinate at vertex " + std::to_string(v));
        }
        if (in_range && classify_triangle(mesh.corner(tri, 0), mesh.corner(tri, 1),
                                          mesh.corner(tri, 2)) == TriangleDefect::out_of_range)
            fail(tri, "has coordinates so close to FLT_MAX that its plane offset overflows float "
                      "(kdpack traces coordinates up to about FLT_MAX / 3: scale the scene down)");
    }
}

Isa choose_isa(const SceneOptions& options) {
    if (!options.isa) return selected_isa();
    require_isa(*options.isa);
    return *options.isa;
}

template <int W>
std::uint32_t lane_bits(std::span<const int, std::size_t(W)> valid) {
    std::uint32_t bits = 0;
    for (int i = 0; i < W; ++i)
        bits |= std::uint32_t{valid[i] != 0} << i;
    return bits;
}

template <int W>
void mark_occluded(RayPacket<W>& rays, std::uint32_t occluded) {
    for (; occluded != 0; occluded &= occluded - 1)
        rays.tfar[std::countr_zero(occluded)] = -kInfinity;
}

} // namespace

namespace detail {
namespace {

/// The empty scene's state: what Scene() and a moved-from Scene hold.
const std::shared_ptr<const SceneState>& empty_state() {
    static const std::shared_ptr<const SceneState> empty = [] {
        auto state = std::make_shared<SceneState>();
        state->tracer4 = &packet_tracer<4>(Isa::scalar);
        state->tracer8 = &packet_tracer<8>(Isa::scalar);
        state->tracer16 = &packet_tracer<16>(Isa::scalar);
        return state;
    }();
    return empty;
}

} // namespace
} // namespace detail

Scene::Scene() : state_(detail::empty_state()) {}

std::shared_ptr<detail::SceneState> detail::make_scene_state(KdTree tree, Isa isa) {
    auto state = std::make_shared<SceneState>();
    state->tree = std::move(tree);
    state->isa = isa;
    state->tracer4 = &packet_tracer<4>(isa);
    state->tracer8 = &packet_tracer<8>(isa);
    state->tracer16 = &packet_tracer<16>(isa);
    return state;
}

Scene::Scene(const MeshView& mesh, const SceneOptions& options)
    : Scene(std::span<const SceneGeometry>(std::array{SceneGeometry{mesh}}), options) {}

Scene::Scene(std::span<const SceneGeometry> geometries, const SceneOptions& options) {
    const Isa isa = choose_isa(options);
    if (options.strict) {
        for (std::size_t g = 0; g < geometries.size(); ++g) {
            try {
                reject_untraceable(geometries[g].mesh);
            } catch (const Error& e) {
                if (geometries.size() == 1) throw;
                detail::rethrow_naming_geometry(e, g);
            }
        }
    }
    auto state =
        detail::make_scene_state(KdTree::build(geometries, options.build, options.watertight), isa);
    state->build_options = options.build;
    // Saved trees hold one mesh without a mask (Scene::save).
    if (geometries.size() == 1 && !state->tree.masked())
        state->mesh = detail::digest_mesh(geometries[0].mesh);
    state_ = std::move(state);
}

Scene Scene::load(const std::filesystem::path& path, const MeshView& mesh,
                  const SceneOptions& options) {
    const Isa isa = choose_isa(options);
    detail::validate_build_options(options.build);
    detail::SavedTree saved = detail::load_kd_tree(path);
    detail::require_same_source(saved, mesh, options.build, options.watertight, path.string());
    // The mesh is the one the tree was built from, so the build's counts say whether strict
    // would have rejected it; the check itself names the triangle.
    const PrecomputeReport& triangles = saved.tree.report().triangles;
    if (options.strict && triangles.non_finite + triangles.out_of_range > 0)
        reject_untraceable(mesh);
    auto state = detail::make_scene_state(std::move(saved.tree), isa);
    state->build_options = saved.options;
    state->mesh = saved.mesh;
    Scene scene;
    scene.state_ = std::move(state);
    return scene;
}

void Scene::save(const std::filesystem::path& path) const {
    const std::size_t geometries = state_->tree.geometry_count();
    if (geometries > 1 || state_->tree.masked())
        throw Error(ErrorCode::invalid_argument,
                    "Scene::save: a saved tree holds one geometry with the default mask, this "
                    "scene has " +
                        (geometries > 1 ? std::to_string(geometries) + " geometries"
                                        : std::string("a geometry mask")));
    if (!state_->mesh)
        throw Error(ErrorCode::invalid_argument,
                    "Scene::save: the empty Scene() (or a scene of no geometry) was built from no "
                    "mesh (build Scene(MeshView{}) to save an empty scene)");
    detail::save_kd_tree(state_->tree, state_->build_options, *state_->mesh, path);
}

Scene::Scene(Scene&& other) noexcept : state_(std::exchange(other.state_, detail::empty_state())) {}

Scene& Scene::operator=(Scene&& other) noexcept {
    if (this != &other) state_ = std::exchange(other.state_, detail::empty_state());
    return *this;
}

Scene::~Scene() = default;

Isa Scene::isa() const {
    return state_->isa;
}

bool Scene::watertight() const {
    return state_->tree.watertight();
}

const KdBuildReport& Scene::report() const {
    return state_->tree.report();
}

Box3 Scene::bounds() const {
    return state_->tree.bounds();
}

bool Scene::intersect(Ray& ray, Hit& hit, const QueryContext& context) const {
    const KdTree& tree = state_->tree;
    return context.stats ? tree.intersect(ray, hit, *context.stats) : tree.intersect(ray, hit);
}

bool Scene::occluded(const Ray& ray, const QueryContext& context) const {
    const KdTree& tree = state_->tree;
    return context.stats ? tree.occluded(ray, *context.stats) : tree.occluded(ray);
}

template <int W>
void Scene::intersect(RayPacket<W>& rays, HitPacket<W>& hits,
                      std::span<const int, std::size_t(W)> valid,
                      const QueryContext& context) const {
    const auto trace = state_->tracer<W>().trace(false, context.stats != nullptr);
    trace(state_->tree, rays, &hits, lane_bits<W>(valid), context.stats);
}

template <int W>
void Scene::occluded(RayPacket<W>& rays, std::span<const int, std::size_t(W)> valid,
                     const QueryContext& context) const {
    const auto trace = state_->tracer<W>().trace(true, context.stats != nullptr);
    mark_occluded(rays, trace(state_->tree, rays, nullptr, lane_bits<W>(valid), context.stats));
}

namespace {

/// The group queries' argument check: one hit packet per ray packet, W valid flags per packet.
template <int W>
void check_group(std::size_t packets, std::size_t hits, std::size_t valid) {
    if (hits != packets || valid != packets * W)
        throw Error(ErrorCode::invalid_argument, "packet group: " + std::to_string(packets) +
                                                     " ray packets need as many hit "
                                                     "packets and " +
                                                     std::to_string(packets * W) +
                                                     " valid flags, got " + std::to_string(hits) +
                                                     " and " + std::to_string(valid));
}

/// Traces a group query's packets: kGroupRays rays at a time as one group (coherent), or
/// packet by packet (incoherent); occlusion (`hits` null) marks the occluded lanes.
template <int W>
void trace_group(const detail::SceneState& state, std::span<RayPacket<W>> rays, HitPacket<W>* hits,
                 std::span<const int> valid, const QueryContext& context) {
    constexpr std::size_t kPackets = kGroupRays / W;
    const detail::PacketTracer<W>& tracer = state.tracer<W>();
    const bool any_hit = hits == nullptr, counted = context.stats != nullptr;
    const auto group = tracer.trace_group(any_hit, counted);
    const auto packet = tracer.trace(any_hit, counted);
    for (std::size_t m = 0; m < rays.size(); m += kPackets) {
        const std::size_t count = std::min(kPackets, rays.size() - m);
        std::uint32_t bits[kPackets], result[kPackets];
        for (std::size_t k = 0; k < count; ++k)
            bits[k] = lane_bits<W>(valid.subspan((m + k) * W).template first<W>());
        if (context.coherence == Coherence::coherent) {
            group(state.tree, &rays[m], hits ? &hits[m] : nullptr, bits, static_cast<int>(count),
                  result, context.stats);
        } else {
            for (std::size_t k = 0; k < count; ++k)
                result[k] = packet(state.tree, rays[m + k], hits ? &hits[m + k] : nullptr, bits[k],
                                   context.stats);
        }
        if (any_hit)
            for (std::size_t k = 0; k < count; ++k)
                mark_occluded(rays[m + k], result[k]);
    }
}

} // namespace

template <int W>
void Scene::intersect(std::span<RayPacket<W>> rays, std::span<HitPacket<W>> hits,
                      std::span<const int> valid, const QueryContext& context) const {
    check_group<W>(rays.size(), hits.size(), valid.size());
    trace_group<W>(*state_, rays, hits.data(), valid, context);
}

template <int W>
void Scene::occluded(std::span<RayPacket<W>> rays, std::span<const int> valid,
                     const QueryContext& context) const {
    check_group<W>(rays.size(), rays.size(), valid.size());
    trace_group<W>(*state_, rays, nullptr, valid, context);
}

#define KDPACK_PACKET_QUERIES(W)                                                                   \
    template void Scene::intersect<W>(RayPacket<W>&, HitPacket<W>&, std::span<const int, W>,       \
                                      const QueryContext&) const;                                  \
    template void Scene::occluded<W>(RayPacket<W>&, std::span<const int, W>, const QueryContext&)  \
        const;                                                                                     \
    template void Scene::intersect<W>(std::span<RayPacket<W>>, std::span<HitPacket<W>>,            \
                                      std::span<const int>, const QueryContext&) const;            \
    template void Scene::occluded<W>(std::span<RayPacket<W>>, std::span<const int>,                \
                                     const QueryContext&) const;
KDPACK_PACKET_QUERIES(4)
KDPACK_PACKET_QUERIES(8)
KDPACK_PACKET_QUERIES(16)
#undef KDPACK_PACKET_QUERIES

} // namespace kdpack
