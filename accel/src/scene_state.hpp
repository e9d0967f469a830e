// What a kdpack::Scene holds: the built tree, the ISA its packet queries run and their
// dispatch tables. Private to the library, its tests and in-tree tools (SceneAccess).
#pragma once

#include <optional>

#include "kd_tree.hpp"
#include "kd_tree_io.hpp"
#include "kdpack/isa.hpp"
#include "kdpack/scene.hpp"
#include "traversal/packet_tracer.hpp"

namespace kdpack::detail {

struct SceneState {
    KdTree tree;
    Isa isa = Isa::scalar;
    const PacketTracer<4>* tracer4 = nullptr;
    const PacketTracer<8>* tracer8 = nullptr;
    const PacketTracer<16>* tracer16 = nullptr;
    /// What Scene::save records besides the tree: the options it was built with and its
    /// mesh's digest (none for the empty Scene(), which has no mesh to be checked against).
    KdBuildOptions build_options;
    std::optional<MeshDigest> mesh;

    /// The packet traversal of W-wide memory packets.
    template <int W>
    const PacketTracer<W>& tracer() const {
        if constexpr (W == 4)
            return *tracer4;
        else if constexpr (W == 8)
            return *tracer8;
        else
            return *tracer16;
    }
};

/// The state behind a Scene, for tests and tools that inspect the tree.
struct SceneAccess {
    static const SceneState& state(const Scene& scene) { return *scene.state_; }
    /// A scene holding `state` (the fuzzer's way to trace a tree it read itself).
    static Scene make(std::shared_ptr<const SceneState> state) {
        Scene scene;
        scene.state_ = std::move(state);
        return scene;
    }
};

/// The state of a scene over `tree` whose packets run `isa` (or the widest ISA below it that
/// has packets of each width).
std::shared_ptr<SceneState> make_scene_state(KdTree tree, Isa isa);

/// The kd-tree of `scene`.
inline const KdTree& scene_tree(const Scene& scene) {
    return SceneAccess::state(scene).tree;
}

} // namespace kdpack::detail
