// What a kdpack::Scene holds: the built tree, the ISA its packet queries run and their
// dispatch tables. Private to the library, its tests and in-tree tools (SceneAccess).
#pragma once

#include "kd_tree.hpp"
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
};

/// The kd-tree of `scene`.
inline const KdTree& scene_tree(const Scene& scene) {
    return SceneAccess::state(scene).tree;
}

} // namespace kdpack::detail
