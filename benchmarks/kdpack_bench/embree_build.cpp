#include "embree_build.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "timing.hpp"

namespace kdpack::bench {

namespace {

const char* quality_name(RTCBuildQuality q) {
    return q == RTC_BUILD_QUALITY_HIGH ? "HIGH" : q == RTC_BUILD_QUALITY_MEDIUM ? "MEDIUM" : "LOW";
}

void check(RTCDevice device, const char* what) {
    const RTCError error = rtcGetDeviceError(device);
    if (error != RTC_ERROR_NONE)
        throw std::runtime_error(std::string("Embree error ") + std::to_string(int(error)) +
                                 " in " + what);
}

} // namespace

EmbreeEngine::EmbreeEngine() {
    device_ = rtcNewDevice("threads=2,start_threads=1,set_affinity=0");
    if (device_ == nullptr) throw std::runtime_error("rtcNewDevice failed");
    // Called from Embree's build threads, possibly at once: atomics, and never refuse.
    rtcSetDeviceMemoryMonitorFunction(
        device_,
        [](void* user, ssize_t bytes, bool) {
            auto* m = static_cast<Memory*>(user);
            const std::int64_t now = m->current.fetch_add(bytes) + bytes;
            std::int64_t peak = m->peak.load();
            while (now > peak && !m->peak.compare_exchange_weak(peak, now)) {
            }
            return true;
        },
        &memory_);
}

EmbreeEngine::~EmbreeEngine() {
    for (RTCScene s : {fast_high_, fast_medium_, robust_high_})
        if (s != nullptr) rtcReleaseScene(s);
    rtcReleaseDevice(device_);
}

RTCScene EmbreeEngine::build(const tools::Mesh& mesh, RTCBuildQuality quality,
                             RTCSceneFlags flags) {
    RTCScene scene = rtcNewScene(device_);
    rtcSetSceneFlags(scene, flags);
    rtcSetSceneBuildQuality(scene, quality);
    RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geometry, quality);
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                               vertices_.data(), 0, 3 * sizeof(float), mesh.vertex_count());
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                               mesh.indices.data(), 0, 3 * sizeof(std::uint32_t),
                               mesh.triangle_count());
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene);
    check(device_, "rtcCommitScene");
    return scene;
}

void EmbreeEngine::build_all(const tools::Mesh& mesh, int reps, const Progress& progress) {
    vertices_ = mesh.positions;
    vertices_.push_back(0.0f);
    progress.step("embree: warm-up build");
    rtcReleaseScene(build(mesh, RTC_BUILD_QUALITY_HIGH, RTC_SCENE_FLAG_NONE));

    struct Config {
        RTCBuildQuality quality;
        RTCSceneFlags flags;
        RTCScene* keep;
    };
    const Config configs[] = {{RTC_BUILD_QUALITY_HIGH, RTC_SCENE_FLAG_NONE, &fast_high_},
                              {RTC_BUILD_QUALITY_MEDIUM, RTC_SCENE_FLAG_NONE, &fast_medium_},
                              {RTC_BUILD_QUALITY_HIGH, RTC_SCENE_FLAG_ROBUST, &robust_high_},
                              {RTC_BUILD_QUALITY_MEDIUM, RTC_SCENE_FLAG_ROBUST, nullptr}};
    for (const Config& c : configs) {
        const std::string name = std::string(quality_name(c.quality)) + "/" +
                                 (c.flags == RTC_SCENE_FLAG_ROBUST ? "ROBUST" : "FAST");
        progress.step("embree: " + std::to_string(reps) + " builds " + name);
        std::vector<double> ms;
        BuildTiming timing;
        for (int r = 0; r < reps; ++r) {
            const std::int64_t before = memory_.current.load();
            memory_.peak.store(before);
            RTCScene scene = nullptr;
            ms.push_back(1e3 * seconds_of([&] { scene = build(mesh, c.quality, c.flags); }));
            timing.bytes =
                static_cast<std::size_t>(std::max<std::int64_t>(0, memory_.current - before));
            timing.peak_bytes =
                static_cast<std::size_t>(std::max<std::int64_t>(0, memory_.peak - before));
            if (r + 1 == reps && c.keep != nullptr) {
                *c.keep = scene;
            } else {
                rtcReleaseScene(scene);
            }
        }
        timing.engine = "embree";
        timing.config = name;
        timing.samples = reps;
        timing.ms = summarize(ms);
        if (c.keep == &fast_high_) traced = builds.size();
        builds.push_back(timing);
    }
}

} // namespace kdpack::bench
