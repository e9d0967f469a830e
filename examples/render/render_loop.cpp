#include "render_loop.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "kdpack_tools/fp_mode.hpp"
#include "kdpack_tools/parallel.hpp"
#include "kdpack_tools/pixel_order.hpp"
#include "kdpack_tools/progress.hpp"
#include "kdpack_tools/random.hpp"
#include "tone_map.hpp"

namespace kdpack::render {

namespace {

constexpr int kBlock = 4;                               // a packet is 4 x 4 pixels
constexpr int kTile = 16;                               // a tile is 16 x 16 pixels
constexpr int kBlocksPerRow = kTile / kBlock;           // 4
constexpr int kPackets = kBlocksPerRow * kBlocksPerRow; // 16 packets per tile
constexpr int kTilePixels = kTile * kTile;
static_assert(kBlock * kBlock == kPacketWidth && kPackets == 16);

// The 4 x 4 block of packet p inside its tile, in Morton order, so that every 4 consecutive
// packets are an 8 x 8 pixel block: the rays Scene's group query traces as one
// (kdpack::kGroupRays).
constexpr int block_x(int p) {
    return tools::morton_x(p) * kBlock;
}
constexpr int block_y(int p) {
    return tools::morton_y(p) * kBlock;
}

// Per-thread buffers, sized once for the largest tile (no allocation per tile).
struct TileScratch {
    std::array<PrimaryPacket, kPackets> packets;
    std::array<PrimaryHits, kPackets> hits;
    std::array<LaneMask, kPackets> masks;
    std::array<Rgb, kTilePixels> sum;
    std::vector<PrimaryHit> primary_hits = std::vector<PrimaryHit>(kTilePixels);
};

struct TileRect {
    int x0, y0, x1, y1; // pixels [x0, x1) x [y0, y1)
};

class TileRenderer {
  public:
    TileRenderer(const RenderJob& job, const tools::PinholeCamera& camera,
                 const TraceBackend& backend, RenderResult& result)
        : job_(job), camera_(camera), backend_(backend), result_(result),
          path_tracer_(job.path, backend), ao_shader_(job.lighting, job.meshes, backend) {}

    void render(const TileRect& tile);
    std::uint64_t primary_traced = 0, secondary_traced = 0;

  private:
    void trace_primary(const TileRect& tile, int sample);
    void shade_hits(const TileRect& tile, int sample);

    const RenderJob& job_;
    const tools::PinholeCamera& camera_;
    const TraceBackend& backend_;
    RenderResult& result_;
    TileScratch scratch_;
    PathTracer path_tracer_;
    AoShader ao_shader_;
};

void TileRenderer::trace_primary(const TileRect& tile, int sample) {
    for (int p = 0; p < kPackets; ++p) {
        PrimaryPacket& rays = scratch_.packets[p];
        clear_hits(scratch_.hits[p]);
        for (int lane = 0; lane < kPacketWidth; ++lane) {
            const int x = tile.x0 + block_x(p) + lane % kBlock;
            const int y = tile.y0 + block_y(p) + lane / kBlock;
            const bool inside = x < tile.x1 && y < tile.y1;
            scratch_.masks[p][lane] = inside ? -1 : 0;
            float jx = 0.5f, jy = 0.5f;
            if (inside && job_.spp > 1) {
                tools::Rng rng(pixel_seed(std::uint64_t(y) * job_.width + x, sample, 0));
                jx = rng.uniform();
                jy = rng.uniform();
            }
            // Inactive lanes still hold a valid ray: Embree's packets read every lane.
            const float px = float(std::min(x, tile.x1 - 1)) + jx;
            const float py = float(std::min(y, tile.y1 - 1)) + jy;
            set_ray(rays, lane, camera_.ray(px / float(job_.width), py / float(job_.height)));
            primary_traced += inside ? 1 : 0;
        }
    }
    backend_.intersect(scratch_.packets, scratch_.hits, scratch_.masks);
}

// Misses and the debug views are done here; shaded hits go to the mode's integrator.
void TileRenderer::shade_hits(const TileRect& tile, int sample) {
    std::size_t count = 0;
    for (int p = 0; p < kPackets; ++p) {
        for (int lane = 0; lane < kPacketWidth; ++lane) {
            if (scratch_.masks[p][lane] == 0) continue;
            const int lx = block_x(p) + lane % kBlock;
            const int ly = block_y(p) + lane / kBlock;
            const int x = tile.x0 + lx, y = tile.y0 + ly;
            const int local = ly * kTile + lx;
            const Ray ray = ray_at(scratch_.packets[p], lane);
            const Hit hit = hit_at(scratch_.packets[p], scratch_.hits[p], lane);
            const std::size_t pixel = std::size_t(y) * job_.width + x;
            if (sample == 0) result_.primary_hits[pixel] = {hit.geom, hit.prim};
            Rgb& sum = scratch_.sum[local];
            if (!hit.valid()) {
                if (job_.kind == ImageKind::shaded) {
                    const Rgb sky = background();
                    sum = {sum.r + sky.r, sum.g + sky.g, sum.b + sky.b};
                } else if (job_.kind == ImageKind::depth) {
                    sum.r = std::numeric_limits<float>::quiet_NaN();
                }
                continue;
            }
            if (job_.kind == ImageKind::normals) {
                const Vec3 n = facing_normal(ray, hit);
                sum = {0.5f + 0.5f * n.x, 0.5f + 0.5f * n.y, 0.5f + 0.5f * n.z};
                continue;
            }
            if (job_.kind == ImageKind::depth) {
                sum.r = hit.t * length(ray.direction); // distance from the eye
                continue;
            }
            scratch_.primary_hits[count++] = {local, pixel, ray, hit};
        }
    }
    const std::span<const PrimaryHit> hits(scratch_.primary_hits.data(), count);
    secondary_traced += job_.mode == ShadingMode::path
                            ? path_tracer_.trace(hits, sample, scratch_.sum)
                            : ao_shader_.trace(hits, sample, scratch_.sum);
}

void TileRenderer::render(const TileRect& tile) {
    scratch_.sum.fill(Rgb{});
    // Debug views show the pixel centre only: an average of normals or depths means nothing.
    const int samples = job_.kind == ImageKind::shaded ? job_.spp : 1;
    for (int s = 0; s < samples; ++s) {
        trace_primary(tile, s);
        shade_hits(tile, s);
    }
    const float scale = 1.0f / float(samples);
    for (int y = tile.y0; y < tile.y1; ++y)
        for (int x = tile.x0; x < tile.x1; ++x) {
            const Rgb& sum = scratch_.sum[(y - tile.y0) * kTile + (x - tile.x0)];
            result_.image.at(x, y) = {sum.r * scale, sum.g * scale, sum.b * scale};
        }
}

// Depth view: distances become grey levels, near = white, far = dark, misses black.
void normalize_depth(Image& image) {
    float lo = std::numeric_limits<float>::infinity(), hi = 0.0f;
    for (const Rgb& p : image.pixels)
        if (std::isfinite(p.r)) lo = std::min(lo, p.r), hi = std::max(hi, p.r);
    const float range = hi > lo ? hi - lo : 1.0f;
    for (Rgb& p : image.pixels) {
        const float v = std::isfinite(p.r) ? 1.0f - 0.85f * (p.r - lo) / range : 0.0f;
        p = {v, v, v};
    }
}

} // namespace

RenderResult render(const RenderJob& job, const TraceBackend& backend, bool show_progress) {
    RenderResult result;
    result.image = Image(job.width, job.height);
    result.image.linear = job.kind == ImageKind::shaded;
    result.primary_hits.assign(std::size_t(job.width) * job.height, PrimitiveId{});
    const int tiles_x = (job.width + kTile - 1) / kTile;
    const int tiles_y = (job.height + kTile - 1) / kTile;
    const tools::PinholeCamera camera(job.view, float(job.width) / float(job.height));
    tools::Progress progress(std::string(backend.name()), std::size_t(tiles_x) * tiles_y,
                             show_progress);
    std::atomic<std::uint64_t> primary{0}, secondary{0};
    const auto start = std::chrono::steady_clock::now();
    // Work items are rows of tiles: enough of them to balance two threads, few enough that
    // each item's scratch buffers are allocated rarely.
    tools::parallel_for_tiles(
        std::size_t(tiles_x) * tiles_y, tiles_x, job.threads,
        [&](std::size_t begin, std::size_t end) {
            tools::enable_ftz_daz(); // both backends trace with denormals flushed (Embree's advice)
            TileRenderer renderer(job, camera, backend, result);
            for (std::size_t t = begin; t < end; ++t) {
                const int tx = int(t % tiles_x), ty = int(t / tiles_x);
                renderer.render({tx * kTile, ty * kTile, std::min(job.width, (tx + 1) * kTile),
                                 std::min(job.height, (ty + 1) * kTile)});
                progress.advance();
            }
            primary += renderer.primary_traced;
            secondary += renderer.secondary_traced;
        });
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.primary_rays = primary;
    result.secondary_rays = secondary;
    if (job.kind == ImageKind::depth) normalize_depth(result.image);
    if (job.kind == ImageKind::shaded && job.mode == ShadingMode::path)
        tone_map(result.image, job.exposure);
    return result;
}

} // namespace kdpack::render
