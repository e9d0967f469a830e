// KdNode: the 8-byte encoding round-trips every field it can hold.
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

#include "kd_node.hpp"

namespace kdpack {
namespace {

TEST(KdNode, InnerRoundTrips) {
    const float splits[] = {0.0f,
                            -0.0f,
                            1.5f,
                            -3.25e7f,
                            std::numeric_limits<float>::min(),
                            std::numeric_limits<float>::max(),
                            1e-40f /* denormal */};
    const std::uint32_t pairs[] = {0u, 1u, 12345u, KdNode::kMaxField};
    for (int axis = 0; axis < 3; ++axis)
        for (float split : splits)
            for (std::uint32_t pair : pairs) {
                const KdNode node = KdNode::inner(axis, split, pair);
                EXPECT_FALSE(node.is_leaf());
                EXPECT_EQ(node.axis(), axis);
                EXPECT_EQ(std::bit_cast<std::uint32_t>(node.split()),
                          std::bit_cast<std::uint32_t>(split));
                EXPECT_EQ(node.below_child(), pair);
            }
}

TEST(KdNode, LeafRoundTrips) {
    const std::uint32_t firsts[] = {0u, 7u, 0xfffffffeu, 0xffffffffu};
    const std::uint32_t counts[] = {0u, 1u, 3u, KdNode::kMaxField};
    for (std::uint32_t first : firsts)
        for (std::uint32_t count : counts) {
            const KdNode node = KdNode::leaf(first, count);
            EXPECT_TRUE(node.is_leaf());
            EXPECT_EQ(node.first_reference(), first);
            EXPECT_EQ(node.reference_count(), count);
        }
}

TEST(KdNode, DefaultIsEmptyLeaf) {
    const KdNode node;
    EXPECT_TRUE(node.is_leaf());
    EXPECT_EQ(node.reference_count(), 0u);
    EXPECT_EQ(node, KdNode::leaf(0, 0));
}

TEST(KdNode, NaNSplitBitsSurvive) {
    // The encoding stores bits, so even a NaN pattern (never produced by the builder) survives.
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const KdNode node = KdNode::inner(2, nan, 5);
    EXPECT_EQ(std::bit_cast<std::uint32_t>(node.split()), std::bit_cast<std::uint32_t>(nan));
    EXPECT_EQ(node.axis(), 2);
    EXPECT_FALSE(node.is_leaf());
}

} // namespace
} // namespace kdpack
