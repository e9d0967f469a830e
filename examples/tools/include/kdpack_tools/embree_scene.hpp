// Embree 3 as the baseline engine, behind kdpack's own ray and hit types, so benchmarks and
// tests trace the very same buffers through both engines. Only built with KDPACK_WITH_EMBREE
// (then KDPACK_HAS_EMBREE is defined). Set-up choices follow ../shared/EMBREE_NOTES.md:
// device "threads=2,start_threads=1,set_affinity=0", shared (padded) geometry buffers so that
// the memory monitor counts only Embree's own memory, and the coherent context flag chosen
// per workload. Every query has Embree's preconditions: pass rays through
// sanitize_for_embree() (embree_ray.hpp) first, or Debian's assert-enabled build may abort.
#pragma once

#include <embree3/rtcore.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "kdpack/mesh.hpp"
#include "kdpack/packet.hpp"
#include "kdpack/ray.hpp"
#include "kdpack/scene.hpp"

namespace kdpack::tools {

/// An Embree device. Errors Embree reports (bad configuration, invalid argument, out of
/// memory) are thrown as kdpack::Error by the adapter call that caused them. Memory that
/// Embree allocates is tracked by a monitor callback (called from any of Embree's threads,
/// hence atomic counters).
class EmbreeDevice {
  public:
    static constexpr const char* kDefaultConfig = "threads=2,start_threads=1,set_affinity=0";

    explicit EmbreeDevice(const std::string& config = kDefaultConfig);
    ~EmbreeDevice();
    EmbreeDevice(const EmbreeDevice&) = delete;
    EmbreeDevice& operator=(const EmbreeDevice&) = delete;

    RTCDevice handle() const { return device_; }
    /// Bytes Embree holds right now (allocations minus frees seen by the monitor).
    std::int64_t bytes() const { return bytes_.load(std::memory_order_relaxed); }
    /// The largest bytes() since construction or the last reset_peak().
    std::int64_t peak_bytes() const { return peak_.load(std::memory_order_relaxed); }
    void reset_peak() { peak_.store(bytes(), std::memory_order_relaxed); }
    /// Throws kdpack::Error if Embree reported an error in this thread since the last check
    /// (the adapter calls it after each set-up call). Why not throw from the error callback:
    /// it runs inside Embree's extern "C" API functions, and unwinding through them is not
    /// something Embree promises to survive.
    void throw_if_error(const char* during) const;

  private:
    static void on_error(void* self, RTCError code, const char* message);
    static bool on_memory(void* self, ssize_t bytes, bool post);

    RTCDevice device_ = nullptr;
    std::atomic<std::int64_t> bytes_{0};
    std::atomic<std::int64_t> peak_{0};
};

/// RTC_BUILD_QUALITY_LOW / MEDIUM (Embree's default, binned SAH) / HIGH (spatial splits).
enum class EmbreeQuality { low, medium, high };
/// RTC_SCENE_FLAG_NONE (fast, not watertight) or RTC_SCENE_FLAG_ROBUST (watertight test).
enum class EmbreeFlags { fast, robust };
/// RTC_INTERSECT_CONTEXT_FLAG_COHERENT (per-octant frustum traversal for packets and streams;
/// about twice as fast on primary rays, half as fast on incoherent ones) or INCOHERENT.
enum class Coherence { coherent, incoherent };

const char* name(EmbreeQuality quality);
const char* name(EmbreeFlags flags);

/// Triangle geometries built from MeshViews, geometry g of the list attached as geomID g with
/// its mask (kdpack::Scene's numbering, so the two report the same geom_id). The scene keeps
/// its own copies of positions (padded by one float: Embree loads vertices 16 bytes at a
/// time) and indices, so the caller's meshes may go away. Queries are const and thread-safe;
/// they never allocate. Hit conventions are kdpack's: Hit{t, u, v, prim, geom, Ng} with u, v
/// Embree's barycentrics and Ng Embree's unnormalised geometric normal; rays carry their mask
/// (Ray::mask, RayPacket::mask) to Embree.
class EmbreeScene {
  public:
    /// One geometry (geomID 0) of `mesh`, mask all ones.
    EmbreeScene(EmbreeDevice& device, const MeshView& mesh,
                EmbreeQuality quality = EmbreeQuality::high, EmbreeFlags flags = EmbreeFlags::fast);
    /// The geometries of `geometries`, in order. Throws kdpack::Error (invalid_mesh, naming the
    /// geometry) for a buffer length not a multiple of 3 or an index out of range, and for an
    /// error Embree reports.
    EmbreeScene(EmbreeDevice& device, std::span<const SceneGeometry> geometries,
                EmbreeQuality quality = EmbreeQuality::high, EmbreeFlags flags = EmbreeFlags::fast);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    RTCScene handle() const { return scene_; }
    /// Wall time of geometry set-up plus rtcCommitScene, in milliseconds.
    double build_ms() const { return build_ms_; }
    /// Embree's memory retained by this scene after the build (monitor delta).
    std::int64_t bytes() const { return bytes_; }
    /// Embree's peak extra memory during the build (monitor delta from before the build).
    std::int64_t peak_build_bytes() const { return peak_build_bytes_; }
    EmbreeQuality quality() const { return quality_; }
    EmbreeFlags flags() const { return flags_; }

    /// rtcIntersect1, Scene::intersect semantics: on a hit sets `hit` and ray.tmax = hit.t and
    /// returns true; on a miss leaves both unchanged. The context flag has no effect on
    /// single rays in Embree; it is accepted for symmetry.
    bool intersect1(Ray& ray, Hit& hit, Coherence coherence = Coherence::incoherent) const;
    /// rtcOccluded1: whether anything is hit within [tmin, tmax].
    bool occluded1(const Ray& ray, Coherence coherence = Coherence::incoherent) const;

    /// rtcIntersect4/8/16 (W = 4, 8, 16) with the packet conventions of kdpack::Scene
    /// (kdpack/packet.hpp): active lanes are valid[i] != 0; a hit writes t into rays.tfar and
    /// Ng, u, v, prim_id, geom_id, inst_id = kInvalidPrim; misses and inactive lanes are left
    /// untouched. The packet is copied into an RTCRayHitW (time 0) and back: a
    /// few hundred bytes per call.
    template <int W>
    void intersect(RayPacket<W>& rays, HitPacket<W>& hits,
                   std::span<const int, std::size_t(W)> valid, Coherence coherence) const;
    /// rtcOccluded4/8/16: an active lane that is occluded gets tfar = -inf; others untouched.
    template <int W>
    void occluded(RayPacket<W>& rays, std::span<const int, std::size_t(W)> valid,
                  Coherence coherence) const;

    /// rtcIntersect1M over `rays`, in streams of kStreamSize rays: hits[i] = the hit of
    /// rays[i], or Hit{} on a miss. Throws kdpack::Error (invalid_argument) if sizes differ.
    void intersect1M(std::span<const Ray> rays, std::span<Hit> hits, Coherence coherence) const;
    /// rtcOccluded1M: occluded[i] = 1 if rays[i] is occluded, else 0.
    void occluded1M(std::span<const Ray> rays, std::span<std::uint8_t> occluded,
                    Coherence coherence) const;

    /// Rays per rtcIntersect1M / rtcOccluded1M call (the stream is converted on the stack).
    static constexpr std::size_t kStreamSize = 64;

  private:
    RTCScene scene_ = nullptr;
    /// Per geometry: 3 floats per vertex + 1 float of padding, and 3 indices per triangle.
    std::vector<std::vector<float>> positions_;
    std::vector<std::vector<std::uint32_t>> indices_;
    double build_ms_ = 0.0;
    std::int64_t bytes_ = 0;
    std::int64_t peak_build_bytes_ = 0;
    EmbreeQuality quality_;
    EmbreeFlags flags_;
};

} // namespace kdpack::tools
