// Predictable out-of-memory (docs/robustness.md, "Scale"): a build whose predicted peak
// exceeds KdBuildOptions::max_memory_bytes, or the machine's memory, is a kdpack::Error
// (out_of_memory) thrown before the build allocates, from KdTree::build and from Scene.
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <utility>

#include "kd_tree.hpp"
#include "kdpack/error.hpp"
#include "kdpack/scene.hpp"
#include "kdpack_tools/procedural.hpp"

namespace kdpack {
namespace {

/// The message of the Error `build` throws, after checking its code.
template <class F>
std::string out_of_memory_message(F&& build) {
    try {
        build();
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::out_of_memory) << e.what();
        return e.what();
    }
    ADD_FAILURE() << "no kdpack::Error";
    return {};
}

TEST(MemoryLimit, EstimateGrowsWithTheMeshAndCoversTheRetainedTree) {
    EXPECT_EQ(kd_build_peak_bytes_estimate(0), 0u);
    EXPECT_LT(kd_build_peak_bytes_estimate(1000), kd_build_peak_bytes_estimate(2000));
    EXPECT_EQ(kd_build_peak_bytes_estimate(std::size_t{1} << 62), SIZE_MAX); // saturates
    // The tree a build keeps is only part of its peak, so the estimate must exceed it, on
    // scenes like the measured ones (docs/robustness.md, "Scale"): a heightfield, a closed
    // sphere, and the soup of kdpack-build-stats --soup (corners within the mean spacing of
    // the centre on each axis).
    const std::size_t n = 20000;
    const float reach = std::cbrt(1.0f / static_cast<float>(n)) / std::sqrt(3.0f);
    for (const tools::Mesh& mesh : {tools::make_terrain(100), tools::make_icosphere(5),
                                    tools::make_random_soup(n, 7, {{0, 0, 0}, {1, 1, 1}}, reach)}) {
        const KdTree tree = KdTree::build(mesh.view());
        EXPECT_GT(kd_build_peak_bytes_estimate(mesh.triangle_count()), tree.report().bytes)
            << mesh.name << ": " << tree.report().bytes_per_triangle << " bytes per triangle";
    }
}

TEST(MemoryLimit, MachineMemoryIsPositiveAndAtMostPhysicalMemory) {
    const std::size_t physical =
        static_cast<std::size_t>(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGE_SIZE);
    EXPECT_GT(kd_machine_memory_bytes(), 0u);
    EXPECT_LE(kd_machine_memory_bytes(), physical);
}

TEST(MemoryLimit, ABuildOverMaxMemoryBytesIsAClearErrorAndOneUnderItBuilds) {
    const tools::Mesh mesh = tools::make_random_soup(5000, 11);
    const std::size_t estimate = kd_build_peak_bytes_estimate(mesh.triangle_count());
    KdBuildOptions options;
    options.max_memory_bytes = estimate - 1;
    const std::string message = out_of_memory_message([&] { KdTree::build(mesh.view(), options); });
    EXPECT_NE(message.find("5000 triangles"), std::string::npos) << message;
    EXPECT_NE(message.find("KdBuildOptions::max_memory_bytes"), std::string::npos) << message;
    SceneOptions scene_options;
    scene_options.build = options;
    out_of_memory_message([&] { Scene scene(mesh.view(), scene_options); });

    options.max_memory_bytes = estimate;
    const KdTree tree = KdTree::build(mesh.view(), options);
    EXPECT_EQ(tree.report().triangles.input, mesh.triangle_count());
    EXPECT_GT(tree.report().references, 0u);
}

/// A mesh of `triangles` whose index buffer is an anonymous mapping that is never touched (the
/// memory checks refuse it before reading a byte), so the test itself needs no memory.
class UntouchedMesh {
  public:
    explicit UntouchedMesh(std::size_t triangles) : bytes_(3 * triangles * sizeof(std::uint32_t)) {
        indices_ =
            mmap(nullptr, bytes_, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
        EXPECT_NE(indices_, MAP_FAILED);
    }
    ~UntouchedMesh() { munmap(indices_, bytes_); }
    UntouchedMesh(const UntouchedMesh&) = delete;
    UntouchedMesh& operator=(const UntouchedMesh&) = delete;
    MeshView view() const {
        return {positions_, std::span(static_cast<const std::uint32_t*>(indices_),
                                      bytes_ / sizeof(std::uint32_t))};
    }

  private:
    std::size_t bytes_;
    void* indices_;
    const float positions_[3] = {0, 0, 0};
};

TEST(MemoryLimit, SizesArePrintedInAUnitThatFits) {
    // The message used to print every size in MB: a one-byte limit read "0.0 MB".
    const tools::Mesh mesh = tools::make_random_soup(5000, 11); // estimate 7,680,000 bytes
    for (const auto& [limit, text] : {std::pair<std::size_t, const char*>{1, "1 B"},
                                      {999, "999 B"},
                                      {3200, "3.2 KB"},
                                      {999'960, "1.0 MB"},
                                      {1'500'000, "1.5 MB"}}) {
        KdBuildOptions options;
        options.max_memory_bytes = limit;
        const std::string message =
            out_of_memory_message([&] { KdTree::build(mesh.view(), options); });
        EXPECT_NE(message.find("needs about 7.7 MB, more than the " + std::string(text) + " of"),
                  std::string::npos)
            << message;
    }
    const std::size_t triangles = 2'100'000'000 / kd_build_peak_bytes_estimate(1) + 1;
    const UntouchedMesh big(triangles);
    KdBuildOptions options;
    options.max_memory_bytes = 1;
    const std::string message = out_of_memory_message([&] { KdTree::build(big.view(), options); });
    EXPECT_NE(message.find("needs about 2.1 GB, more than the 1 B of"), std::string::npos)
        << message;
}

TEST(MemoryLimit, AMeshLargerThanTheMachineIsRefusedBeforeAnyAllocation) {
    // Enough triangles for the estimate to exceed the machine: the error must come before the
    // builder reads, copies or allocates anything.
    const UntouchedMesh mesh(kd_machine_memory_bytes() / kd_build_peak_bytes_estimate(1) + 1);
    const std::string message = out_of_memory_message([&] { Scene scene(mesh.view()); });
    EXPECT_NE(message.find("this machine gives"), std::string::npos) << message;
}

} // namespace
} // namespace kdpack
