#include "kdpack_build.hpp"

#include "allocation_counter.hpp"
#include "timing.hpp"

namespace kdpack::bench {

KdpackEngine build_kdpack(std::span<const SceneGeometry> geometries, int trace_threads, int reps,
                          const tools::Progress& progress) {
    KdpackEngine engine;
    const auto build = [&](int threads) {
        SceneOptions options;
        options.build.threads = threads;
        return std::make_unique<Scene>(geometries, options);
    };
    progress.step("kdpack: warm-up build");
    build(trace_threads);
    for (int threads : {1, 2}) {
        progress.step("kdpack: " + std::to_string(reps) + " builds with " +
                      std::to_string(threads) + " thread(s)");
        std::unique_ptr<Scene> scene;
        std::vector<double> ms;
        for (int r = 0; r < reps; ++r) {
            scene.reset(); // free the previous tree first, so builds do not overlap in memory
            ms.push_back(1e3 * seconds_of([&] { scene = build(threads); }));
        }
        // The peak from one more, untimed build: counting slows the allocations down.
        scene.reset();
        const std::size_t peak = peak_heap_growth([&] { scene = build(threads); });
        BuildTiming timing;
        timing.engine = "kdpack";
        timing.config = "threads=" + std::to_string(threads);
        timing.samples = reps;
        timing.ms = summarize(ms);
        timing.bytes = scene->report().bytes;
        timing.peak_bytes = peak;
        engine.builds.push_back(timing);
        if (threads == trace_threads) {
            engine.scene = std::move(scene);
            engine.traced = engine.builds.size() - 1;
        }
    }
    progress.step("kdpack: watertight build");
    SceneOptions watertight;
    watertight.build.threads = trace_threads;
    watertight.watertight = true;
    engine.watertight = std::make_unique<Scene>(geometries, watertight);
    return engine;
}

} // namespace kdpack::bench
