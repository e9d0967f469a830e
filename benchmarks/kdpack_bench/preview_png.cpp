#include "preview_png.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "kdpack_tools/png.hpp"
#include "kdpack_tools/workloads.hpp"

namespace kdpack::bench {

namespace {

std::uint8_t to_byte(float v) {
    return static_cast<std::uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
}

} // namespace

void write_preview_png(const std::string& path, int width, int height,
                       const PrimaryWorkload& primary, const TraceResults& hits,
                       std::span<const SceneGeometry> geometries) {
    float near = kInfinity, far = 0.0f;
    for (std::size_t i = 0; i < hits.size(); ++i) {
        if (!hits.hit(i)) continue;
        near = std::min(near, hits.t[i]);
        far = std::max(far, hits.t[i]);
    }
    const float range = far > near ? far - near : 1.0f;
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(width) * height * 3, 0);
    for (std::size_t i = 0; i < hits.size(); ++i) {
        std::uint8_t* px = &rgb[3 * std::size_t{primary.pixel[i]}];
        if (!hits.hit(i)) {
            px[0] = 40, px[1] = 44, px[2] = 56; // background
            continue;
        }
        const Vec3 n = tools::unit_normal(geometries[hits.geom[i]].mesh, hits.prim[i]);
        const Vec3 d = normalize(primary.workload.rays[i].direction);
        const float facing = 0.35f + 0.65f * std::fabs(dot(n, d));
        const float depth = 1.0f - 0.6f * (hits.t[i] - near) / range;
        const float shade = facing * depth;
        px[0] = to_byte((0.5f + 0.5f * n.x) * shade);
        px[1] = to_byte((0.5f + 0.5f * n.y) * shade);
        px[2] = to_byte((0.5f + 0.5f * n.z) * shade);
    }
    tools::write_png(path, width, height, 3, rgb);
}

} // namespace kdpack::bench
