#include "embree_build.hpp"

#include <algorithm>
#include <cctype>
#include <string>

#include "timing.hpp"

namespace kdpack::bench {

namespace {

/// "HIGH/FAST" from the adapter's "high" and "fast", as EMBREE_NOTES.md writes them.
std::string config_name(tools::EmbreeQuality quality, tools::EmbreeFlags flags) {
    std::string text = std::string(tools::name(quality)) + "/" + tools::name(flags);
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    return text;
}

} // namespace

void EmbreeEngine::build_all(std::span<const SceneGeometry> geometries, int reps,
                             const tools::Progress& progress) {
    using tools::EmbreeFlags;
    using tools::EmbreeQuality;
    progress.step("embree: warm-up build");
    tools::EmbreeScene(device_, geometries, EmbreeQuality::high, EmbreeFlags::fast);

    struct Config {
        EmbreeQuality quality;
        EmbreeFlags flags;
        std::unique_ptr<tools::EmbreeScene>* keep;
    };
    const Config configs[] = {{EmbreeQuality::high, EmbreeFlags::fast, &fast_high_},
                              {EmbreeQuality::medium, EmbreeFlags::fast, &fast_medium_},
                              {EmbreeQuality::high, EmbreeFlags::robust, &robust_high_},
                              {EmbreeQuality::medium, EmbreeFlags::robust, nullptr}};
    for (const Config& c : configs) {
        BuildTiming timing;
        timing.engine = "embree";
        timing.config = config_name(c.quality, c.flags);
        progress.step("embree: " + std::to_string(reps) + " builds " + timing.config);
        std::vector<double> ms;
        std::unique_ptr<tools::EmbreeScene> scene;
        for (int r = 0; r < reps; ++r) {
            scene.reset(); // free the previous build first: the monitor then sees one scene
            scene = std::make_unique<tools::EmbreeScene>(device_, geometries, c.quality, c.flags);
            ms.push_back(scene->build_ms());
        }
        timing.samples = reps;
        timing.ms = summarize(ms);
        timing.bytes = static_cast<std::size_t>(scene->bytes());
        timing.peak_bytes = static_cast<std::size_t>(scene->peak_build_bytes());
        if (c.keep == &fast_high_) traced = builds.size();
        builds.push_back(timing);
        if (c.keep != nullptr) *c.keep = std::move(scene);
    }
}

} // namespace kdpack::bench
