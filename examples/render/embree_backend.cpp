#include "embree_backend.hpp"

#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace kdpack::render {

namespace {

// kdpack's packets are laid out as Embree's (tests/simd/packet_layout_test.cpp checks every
// offset), so an RTCRayHit16 is just the two packets side by side.
static_assert(sizeof(RTCRay16) == sizeof(PrimaryPacket) && sizeof(RTCHit16) == sizeof(PrimaryHits));
static_assert(std::is_trivially_copyable_v<PrimaryPacket> &&
              std::is_trivially_copyable_v<PrimaryHits>);

void check(RTCDevice device, const char* what) {
    const RTCError error = rtcGetDeviceError(device);
    if (error != RTC_ERROR_NONE)
        throw std::runtime_error(std::string("Embree: ") + what + " failed (error " +
                                 std::to_string(int(error)) + ")");
}

RTCRay to_embree(const Ray& ray) {
    RTCRay r;
    r.org_x = ray.origin.x;
    r.org_y = ray.origin.y;
    r.org_z = ray.origin.z;
    r.tnear = ray.tmin;
    r.dir_x = ray.direction.x;
    r.dir_y = ray.direction.y;
    r.dir_z = ray.direction.z;
    r.time = 0.0f;
    r.tfar = ray.tmax;
    r.mask = ~0u;
    r.id = 0;
    r.flags = 0;
    return r;
}

} // namespace

EmbreeBackend::EmbreeBackend(const tools::Mesh& mesh) {
    // set_affinity=0: with 1, Embree pins the calling thread and every thread it starts
    // later to one core (../shared/EMBREE_NOTES.md).
    device_ = rtcNewDevice("threads=2,start_threads=1,set_affinity=0");
    if (device_ == nullptr) throw std::runtime_error("Embree: rtcNewDevice failed");
    scene_ = rtcNewScene(device_);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
    RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    vertices_.assign(mesh.positions.begin(), mesh.positions.end());
    vertices_.push_back(0.0f);
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                               vertices_.data(), 0, 3 * sizeof(float), mesh.vertex_count());
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                               mesh.indices.data(), 0, 3 * sizeof(std::uint32_t),
                               mesh.triangle_count());
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene_, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene_);
    check(device_, "building the scene");
}

EmbreeBackend::~EmbreeBackend() {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
}

void EmbreeBackend::intersect(std::span<PrimaryPacket> packets, std::span<PrimaryHits> hits,
                              std::span<const LaneMask> masks) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT; // camera packets are coherent
    for (std::size_t i = 0; i < packets.size(); ++i) {
        // rtcIntersect16 wants both the packet and the valid mask 64-byte aligned.
        alignas(64) RTCRayHit16 rayhit;
        alignas(64) LaneMask valid = masks[i];
        std::memcpy(&rayhit.ray, &packets[i], sizeof(PrimaryPacket));
        std::memcpy(&rayhit.hit, &hits[i], sizeof(PrimaryHits));
        for (int lane = 0; lane < kPacketWidth; ++lane) { // fields kdpack ignores
            rayhit.ray.time[lane] = 0.0f;
            rayhit.ray.mask[lane] = ~0u; // Embree tests ray mask & geometry mask
            rayhit.ray.id[lane] = 0;
            rayhit.ray.flags[lane] = 0;
        }
        rtcIntersect16(valid.data(), scene_, &context, &rayhit);
        std::memcpy(&packets[i], &rayhit.ray, sizeof(PrimaryPacket));
        std::memcpy(&hits[i], &rayhit.hit, sizeof(PrimaryHits));
    }
}

void EmbreeBackend::occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded) const {
    // One buffer per tracing thread, grown to the largest stream once.
    thread_local std::vector<RTCRay> stream;
    stream.resize(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i)
        stream[i] = to_embree(rays[i]);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context); // incoherent: AO rays go everywhere
    rtcOccluded1M(scene_, &context, stream.data(), unsigned(stream.size()), sizeof(RTCRay));
    for (std::size_t i = 0; i < rays.size(); ++i)
        occluded[i] = stream[i].tfar == -kInfinity ? 1 : 0; // Embree marks a hit so
}

} // namespace kdpack::render
