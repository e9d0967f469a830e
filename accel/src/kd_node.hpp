// The flattened kd-tree node: 8 bytes, two 32-bit words (pbrt-v4's KdAccelNode layout, with
// the children stored as an adjacent pair instead of "below child next").
//
//   word 0   inner: split position (float bits)     leaf: index of its first reference
//   word 1   bits 0-1: axis 0/1/2, or 3 for a leaf
//            bits 2-31 inner: index of the child pair (below = pair, above = pair + 1)
//                      leaf:  number of triangle references of the leaf
//
// An adjacent pair keeps both children in one cache line most of the time, and both
// children are addressed by one index, which the packet traversal (which often visits
// both) likes. Byte map: docs/data_layout.md, section "kd-tree nodes".
#pragma once

#include <bit>
#include <cstdint>

namespace kdpack {

/// One node of the flattened kd-tree; see the file comment for the encoding.
class KdNode {
  public:
    /// Largest child-pair index or leaf reference count the 30-bit field holds.
    static constexpr std::uint32_t kMaxField = (1u << 30) - 1;

    /// An empty leaf.
    constexpr KdNode() : KdNode(0, kLeafTag) {}

    /// An inner node splitting `axis` (0, 1, 2) at `split`, with children at `pair`
    /// (below the plane) and `pair + 1` (above). Preconditions: axis < 3, pair <= kMaxField.
    static constexpr KdNode inner(int axis, float split, std::uint32_t pair) {
        return KdNode(std::bit_cast<std::uint32_t>(split),
                      (pair << 2) | static_cast<std::uint32_t>(axis));
    }
    /// A leaf holding references [first, first + count) of KdTree::references().
    /// Precondition: count <= kMaxField.
    static constexpr KdNode leaf(std::uint32_t first, std::uint32_t count) {
        return KdNode(first, (count << 2) | kLeafTag);
    }

    constexpr bool is_leaf() const { return (word1_ & 3u) == kLeafTag; }
    /// Split axis of an inner node.
    constexpr int axis() const { return static_cast<int>(word1_ & 3u); }
    /// Split position of an inner node.
    constexpr float split() const { return std::bit_cast<float>(word0_); }
    /// Index of the below child of an inner node; the above child follows it.
    constexpr std::uint32_t below_child() const { return word1_ >> 2; }
    /// Index of the first reference of a leaf.
    constexpr std::uint32_t first_reference() const { return word0_; }
    /// Number of references of a leaf (0 for an empty leaf).
    constexpr std::uint32_t reference_count() const { return word1_ >> 2; }

    friend constexpr bool operator==(const KdNode&, const KdNode&) = default;

  private:
    static constexpr std::uint32_t kLeafTag = 3;
    constexpr KdNode(std::uint32_t word0, std::uint32_t word1) : word0_(word0), word1_(word1) {}

    std::uint32_t word0_;
    std::uint32_t word1_;
};
static_assert(sizeof(KdNode) == 8 && alignof(KdNode) == 4);

} // namespace kdpack
