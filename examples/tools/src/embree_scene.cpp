#include "kdpack_tools/embree_scene.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <string>

#include "kdpack/error.hpp"

namespace kdpack::tools {

namespace {

// Embree keeps its error code per thread (rtcGetDeviceError); keep the message the same way.
thread_local std::string t_embree_message;

ErrorCode code_of(RTCError error) {
    switch (error) {
    case RTC_ERROR_OUT_OF_MEMORY:
        return ErrorCode::out_of_memory;
    case RTC_ERROR_UNSUPPORTED_CPU:
        return ErrorCode::unsupported_isa;
    default:
        return ErrorCode::invalid_argument;
    }
}

RTCIntersectContext context_for(Coherence coherence) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = coherence == Coherence::coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT
                                                     : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    return context;
}

/// kdpack's ray as Embree's (time 0; Debian's build has ray masks enabled, so the mask counts).
RTCRay to_embree(const Ray& r) {
    RTCRay e;
    e.org_x = r.origin.x;
    e.org_y = r.origin.y;
    e.org_z = r.origin.z;
    e.tnear = r.tmin;
    e.dir_x = r.direction.x;
    e.dir_y = r.direction.y;
    e.dir_z = r.direction.z;
    e.time = 0.0f;
    e.tfar = r.tmax;
    e.mask = r.mask;
    e.id = 0;
    e.flags = 0;
    return e;
}

RTCRayHit to_embree_hit(const Ray& r) {
    RTCRayHit rh;
    rh.ray = to_embree(r);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

Hit hit_of(const RTCRayHit& rh) {
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return Hit{};
    return {rh.ray.tfar,   rh.hit.u,      rh.hit.v,
            rh.hit.primID, rh.hit.geomID, {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z}};
}

// The Embree packet types and entry points for each width.
template <class RayHitType, class RayType,
          void (*Intersect)(const int*, RTCScene, RTCIntersectContext*, RayHitType*),
          void (*Occluded)(const int*, RTCScene, RTCIntersectContext*, RayType*)>
struct PacketApi {
    using RayHit = RayHitType;
    using Ray = RayType;
    static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) {
        Intersect(v, s, c, r);
    }
    static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) {
        Occluded(v, s, c, r);
    }
};
template <int W>
struct Packet;
template <>
struct Packet<4> : PacketApi<RTCRayHit4, RTCRay4, rtcIntersect4, rtcOccluded4> {};
template <>
struct Packet<8> : PacketApi<RTCRayHit8, RTCRay8, rtcIntersect8, rtcOccluded8> {};
template <>
struct Packet<16> : PacketApi<RTCRayHit16, RTCRay16, rtcIntersect16, rtcOccluded16> {};

/// Embree loads the valid mask with one aligned vector load (it crashed on a std::array<int,
/// 16> at a 16-byte address): copy it to packet alignment.
template <int W>
struct AlignedValid {
    alignas(4 * W) int lanes[W];
    explicit AlignedValid(std::span<const int, std::size_t(W)> valid) {
        std::copy(valid.begin(), valid.end(), lanes);
    }
};

template <int W, class EmbreeRay>
void copy_rays(const RayPacket<W>& in, EmbreeRay& out) {
    for (int i = 0; i < W; ++i) {
        out.org_x[i] = in.org_x[i];
        out.org_y[i] = in.org_y[i];
        out.org_z[i] = in.org_z[i];
        out.tnear[i] = in.tnear[i];
        out.dir_x[i] = in.dir_x[i];
        out.dir_y[i] = in.dir_y[i];
        out.dir_z[i] = in.dir_z[i];
        out.time[i] = 0.0f;
        out.tfar[i] = in.tfar[i];
        out.mask[i] = in.mask[i];
        out.id[i] = static_cast<unsigned>(i);
        out.flags[i] = 0;
    }
}

} // namespace

// --- device ------------------------------------------------------------------------------------

EmbreeDevice::EmbreeDevice(const std::string& config) {
    device_ = rtcNewDevice(config.c_str());
    if (device_ == nullptr) {
        const RTCError error = rtcGetDeviceError(nullptr);
        throw Error(code_of(error), "rtcNewDevice(\"" + config + "\") failed (Embree error " +
                                        std::to_string(static_cast<int>(error)) + ")");
    }
    rtcSetDeviceErrorFunction(device_, &EmbreeDevice::on_error, this);
    rtcSetDeviceMemoryMonitorFunction(device_, &EmbreeDevice::on_memory, this);
}

EmbreeDevice::~EmbreeDevice() {
    rtcReleaseDevice(device_);
}

void EmbreeDevice::on_error(void*, RTCError, const char* message) {
    t_embree_message = message ? message : "";
}

bool EmbreeDevice::on_memory(void* self, ssize_t bytes, bool) {
    auto& device = *static_cast<EmbreeDevice*>(self);
    const std::int64_t now = device.bytes_.fetch_add(bytes, std::memory_order_relaxed) + bytes;
    std::int64_t peak = device.peak_.load(std::memory_order_relaxed);
    while (now > peak &&
           !device.peak_.compare_exchange_weak(peak, now, std::memory_order_relaxed)) {
    }
    return true; // never veto an allocation
}

void EmbreeDevice::throw_if_error(const char* during) const {
    const RTCError error = rtcGetDeviceError(device_);
    if (error == RTC_ERROR_NONE) return;
    throw Error(code_of(error),
                std::string("Embree error during ") + during + ": " + t_embree_message);
}

// --- scene -------------------------------------------------------------------------------------

const char* name(EmbreeQuality quality) {
    switch (quality) {
    case EmbreeQuality::low:
        return "low";
    case EmbreeQuality::medium:
        return "medium";
    case EmbreeQuality::high:
        return "high";
    }
    return "?";
}

const char* name(EmbreeFlags flags) {
    return flags == EmbreeFlags::robust ? "robust" : "fast";
}

EmbreeScene::EmbreeScene(EmbreeDevice& device, const MeshView& mesh, EmbreeQuality quality,
                         EmbreeFlags flags)
    : EmbreeScene(device, std::span<const SceneGeometry>(std::array{SceneGeometry{mesh}}), quality,
                  flags) {}

EmbreeScene::EmbreeScene(EmbreeDevice& device, std::span<const SceneGeometry> geometries,
                         EmbreeQuality quality, EmbreeFlags flags)
    : quality_(quality), flags_(flags) {
    for (std::size_t g = 0; g < geometries.size(); ++g) {
        const MeshView& mesh = geometries[g].mesh;
        const std::string which = "EmbreeScene: geometry " + std::to_string(g) + ": ";
        if (mesh.positions.size() % 3 != 0 || mesh.indices.size() % 3 != 0)
            throw Error(ErrorCode::invalid_mesh, which + "buffer length not a multiple of 3");
        const std::size_t vertices = mesh.vertex_count();
        if (std::any_of(mesh.indices.begin(), mesh.indices.end(),
                        [vertices](std::uint32_t i) { return i >= vertices; }))
            throw Error(ErrorCode::invalid_mesh, which + "vertex index out of range");
        // Own, padded copies: Embree reads the last vertex with a 16-byte load.
        positions_.emplace_back(mesh.positions.begin(), mesh.positions.end());
        positions_.back().push_back(0.0f);
        indices_.emplace_back(mesh.indices.begin(), mesh.indices.end());
    }

    const std::int64_t before = device.bytes();
    device.reset_peak();
    const auto start = std::chrono::steady_clock::now();

    scene_ = rtcNewScene(device.handle());
    device.throw_if_error("rtcNewScene");
    rtcSetSceneFlags(scene_,
                     flags == EmbreeFlags::robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
    constexpr RTCBuildQuality kQualities[] = {RTC_BUILD_QUALITY_LOW, RTC_BUILD_QUALITY_MEDIUM,
                                              RTC_BUILD_QUALITY_HIGH};
    rtcSetSceneBuildQuality(scene_, kQualities[static_cast<int>(quality)]);

    for (std::size_t g = 0; g < geometries.size(); ++g) {
        RTCGeometry geometry = rtcNewGeometry(device.handle(), RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                   positions_[g].data(), 0, 3 * sizeof(float),
                                   geometries[g].mesh.vertex_count());
        rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                   indices_[g].data(), 0, 3 * sizeof(std::uint32_t),
                                   geometries[g].mesh.triangle_count());
        rtcSetGeometryMask(geometry, geometries[g].mask);
        rtcCommitGeometry(geometry);
        rtcAttachGeometryByID(scene_, geometry, static_cast<unsigned>(g));
        rtcReleaseGeometry(geometry); // the scene holds it now
    }
    rtcCommitScene(scene_);
    build_ms_ =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    try {
        device.throw_if_error("the scene build");
    } catch (...) {
        rtcReleaseScene(scene_);
        throw;
    }
    bytes_ = device.bytes() - before;
    peak_build_bytes_ = device.peak_bytes() - before;
}

EmbreeScene::~EmbreeScene() {
    rtcReleaseScene(scene_);
}

bool EmbreeScene::intersect1(Ray& ray, Hit& hit, Coherence coherence) const {
    RTCIntersectContext context = context_for(coherence);
    RTCRayHit rh = to_embree_hit(ray);
    rtcIntersect1(scene_, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    hit = hit_of(rh);
    ray.tmax = hit.t;
    return true;
}

bool EmbreeScene::occluded1(const Ray& ray, Coherence coherence) const {
    RTCIntersectContext context = context_for(coherence);
    RTCRay r = to_embree(ray);
    rtcOccluded1(scene_, &context, &r);
    return r.tfar == -kInfinity;
}

template <int W>
void EmbreeScene::intersect(RayPacket<W>& rays, HitPacket<W>& hits,
                            std::span<const int, std::size_t(W)> valid, Coherence coherence) const {
    RTCIntersectContext context = context_for(coherence);
    typename Packet<W>::RayHit rh;
    copy_rays<W>(rays, rh.ray);
    std::fill(std::begin(rh.hit.geomID), std::end(rh.hit.geomID), RTC_INVALID_GEOMETRY_ID);
    const AlignedValid<W> mask(valid);
    Packet<W>::intersect(mask.lanes, scene_, &context, &rh);
    for (int i = 0; i < W; ++i) {
        if (valid[i] == 0 || rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
        set_hit(rays, hits, i,
                Hit{rh.ray.tfar[i],
                    rh.hit.u[i],
                    rh.hit.v[i],
                    rh.hit.primID[i],
                    rh.hit.geomID[i],
                    {rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]}});
    }
}

template <int W>
void EmbreeScene::occluded(RayPacket<W>& rays, std::span<const int, std::size_t(W)> valid,
                           Coherence coherence) const {
    RTCIntersectContext context = context_for(coherence);
    typename Packet<W>::Ray r;
    copy_rays<W>(rays, r);
    const AlignedValid<W> mask(valid);
    Packet<W>::occluded(mask.lanes, scene_, &context, &r);
    for (int i = 0; i < W; ++i)
        if (valid[i] != 0 && r.tfar[i] == -kInfinity) rays.tfar[i] = -kInfinity;
}

template void EmbreeScene::intersect<4>(RayPacket<4>&, HitPacket<4>&, std::span<const int, 4>,
                                        Coherence) const;
template void EmbreeScene::intersect<8>(RayPacket<8>&, HitPacket<8>&, std::span<const int, 8>,
                                        Coherence) const;
template void EmbreeScene::intersect<16>(RayPacket<16>&, HitPacket<16>&, std::span<const int, 16>,
                                         Coherence) const;
template void EmbreeScene::occluded<4>(RayPacket<4>&, std::span<const int, 4>, Coherence) const;
template void EmbreeScene::occluded<8>(RayPacket<8>&, std::span<const int, 8>, Coherence) const;
template void EmbreeScene::occluded<16>(RayPacket<16>&, std::span<const int, 16>, Coherence) const;

void EmbreeScene::intersect1M(std::span<const Ray> rays, std::span<Hit> hits,
                              Coherence coherence) const {
    if (rays.size() != hits.size())
        throw Error(ErrorCode::invalid_argument,
                    "EmbreeScene::intersect1M: rays and hits differ in size");
    RTCIntersectContext context = context_for(coherence);
    alignas(64) RTCRayHit stream[kStreamSize];
    for (std::size_t begin = 0; begin < rays.size(); begin += kStreamSize) {
        const std::size_t n = std::min(kStreamSize, rays.size() - begin);
        for (std::size_t i = 0; i < n; ++i)
            stream[i] = to_embree_hit(rays[begin + i]);
        rtcIntersect1M(scene_, &context, stream, static_cast<unsigned>(n), sizeof(RTCRayHit));
        for (std::size_t i = 0; i < n; ++i)
            hits[begin + i] = hit_of(stream[i]);
    }
}

void EmbreeScene::occluded1M(std::span<const Ray> rays, std::span<std::uint8_t> occluded,
                             Coherence coherence) const {
    if (rays.size() != occluded.size())
        throw Error(ErrorCode::invalid_argument,
                    "EmbreeScene::occluded1M: rays and results differ in size");
    RTCIntersectContext context = context_for(coherence);
    alignas(64) RTCRay stream[kStreamSize];
    for (std::size_t begin = 0; begin < rays.size(); begin += kStreamSize) {
        const std::size_t n = std::min(kStreamSize, rays.size() - begin);
        for (std::size_t i = 0; i < n; ++i)
            stream[i] = to_embree(rays[begin + i]);
        rtcOccluded1M(scene_, &context, stream, static_cast<unsigned>(n), sizeof(RTCRay));
        for (std::size_t i = 0; i < n; ++i)
            occluded[begin + i] = stream[i].tfar == -kInfinity ? 1 : 0;
    }
}

} // namespace kdpack::tools
