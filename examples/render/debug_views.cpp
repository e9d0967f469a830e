#include "debug_views.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <vector>

#include "kdpack_tools/parallel.hpp"

namespace kdpack::render {

Rgb heat_color(float t) {
    static constexpr std::array<Rgb, 5> kRamp = {{{0.001f, 0.000f, 0.014f},
                                                  {0.341f, 0.062f, 0.429f},
                                                  {0.736f, 0.216f, 0.330f},
                                                  {0.978f, 0.557f, 0.035f},
                                                  {0.988f, 1.000f, 0.645f}}};
    const float x = std::clamp(t, 0.0f, 1.0f) * float(kRamp.size() - 1);
    const std::size_t i = std::min(std::size_t(x), kRamp.size() - 2);
    const float f = x - float(i);
    const Rgb& a = kRamp[i];
    const Rgb& b = kRamp[i + 1];
    return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

Image render_step_heat_map(const Scene& scene, const RenderJob& job, StepSummary& summary) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::uint64_t> steps(std::size_t(job.width) * job.height);
    const tools::PinholeCamera camera(job.view, float(job.width) / float(job.height));
    tools::parallel_for_tiles(
        std::size_t(job.height), 1, job.threads, [&](std::size_t y0, std::size_t y1) {
            for (std::size_t y = y0; y < y1; ++y)
                for (int x = 0; x < job.width; ++x) {
                    Ray ray = camera.pixel_ray(std::size_t(x), y, std::size_t(job.width),
                                               std::size_t(job.height));
                    Hit hit;
                    TraversalStats stats;
                    scene.intersect(ray, hit, {.stats = &stats});
                    steps[y * job.width + x] = stats.inner_steps + stats.leaves;
                }
        });
    summary.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    std::vector<std::uint64_t> sorted = steps;
    std::sort(sorted.begin(), sorted.end());
    summary.min = sorted.front();
    summary.max = sorted.back();
    summary.scale = std::max<std::uint64_t>(1, sorted[sorted.size() * 99 / 100]);
    double total = 0.0;
    for (std::uint64_t s : steps)
        total += double(s);
    summary.mean = total / double(steps.size());

    Image image(job.width, job.height);
    image.linear = false;
    // 32 colour bands: plenty to read the map, and it keeps the PNG of a noisy map small.
    constexpr float kBands = 32.0f;
    for (std::size_t i = 0; i < steps.size(); ++i) {
        const float t = std::min(1.0f, float(steps[i]) / float(summary.scale));
        image.pixels[i] = heat_color(std::floor(t * kBands) / kBands);
    }
    return image;
}

} // namespace kdpack::render
