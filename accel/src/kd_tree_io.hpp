// Saved kd-trees: the versioned binary format behind Scene::save and Scene::load.
//
// A file is a fixed header (magic, format version, byte-order mark, element sizes, the mesh's
// hash, the build options that shape the tree, array counts, bounds, the build report), the
// tree's arrays (nodes, triangles, references, watertight triangles), each starting at a
// multiple of 64 bytes, and an XXH64 checksum of every byte before it. Only ISA-independent
// data is saved: the same mesh and options give the same bytes whatever the ISA or thread
// count, and a file loads on any machine of the same byte order. The byte map is in
// docs/data_layout.md ("Saved trees"); the offsets below are the ones it lists.
//
// Reading checks, in order: the magic, the byte order, the version, the header's sizes, the
// file's length against the counts (before allocating anything), the checksum, and then the
// content itself, so that a file whose checksum is right but whose content is not (written by
// a buggy or hostile writer) cannot make a traversal read out of bounds: every child pair and
// reference range lies inside its array, every reference names a triangle, the depth fits the
// traversal stacks, each node but the root has exactly one parent, placed before it (no
// cycles), and every projection axis and primitive id is in range.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "kd_tree.hpp"
#include "kdpack/kd_build.hpp"
#include "kdpack/mesh.hpp"

namespace kdpack::detail {

/// The identity of a mesh a saved tree records: hash = XXH64 (hash64.hpp) of the index bytes,
/// seeded with the XXH64 (seed 0) of the position bytes, and the two buffer lengths.
struct MeshDigest {
    std::uint64_t hash = 0;
    std::uint64_t floats = 0;  ///< positions.size()
    std::uint64_t indices = 0; ///< indices.size()
    friend bool operator==(const MeshDigest&, const MeshDigest&) = default;
};

/// The digest of `mesh`'s bytes (one pass over both buffers).
MeshDigest digest_mesh(const MeshView& mesh);

/// What a saved file holds: the tree, the options that shaped it and its mesh's digest.
struct SavedTree {
    KdTree tree;
    /// traversal_cost, intersection_cost, empty_bonus and max_references_per_triangle as
    /// saved; the depth limit used is tree.report().max_depth_limit; the other fields (which do
    /// not shape the tree) keep their defaults.
    KdBuildOptions options;
    MeshDigest mesh;
};

/// Byte offsets of the format (docs/data_layout.md, "Saved trees"). Little-endian machines
/// write and read it; the byte-order mark tells a file of the other order apart.
namespace saved {
inline constexpr char kMagic[8] = {'K', 'D', 'P', 'K', 'T', 'R', 'E', 'E'};
/// 2: KdTriangle's last word is n_k (it was a zero spare word in 1).
inline constexpr std::uint32_t kVersion = 2;
inline constexpr std::uint32_t kByteOrderMark = 0x01020304u;
inline constexpr std::uint32_t kWatertightFlag = 1u;
/// Every array starts at a multiple of this, zero bytes filling the gaps.
inline constexpr std::size_t kArrayAlignment = 64;
inline constexpr std::size_t kHeaderSize = 384;
inline constexpr std::size_t kChecksumSize = 8;

inline constexpr std::size_t kMagicAt = 0;             // char[8]
inline constexpr std::size_t kVersionAt = 8;           // u32
inline constexpr std::size_t kByteOrderAt = 12;        // u32
inline constexpr std::size_t kHeaderSizeAt = 16;       // u32
inline constexpr std::size_t kNodeSizeAt = 20;         // u32 sizeof(KdNode)
inline constexpr std::size_t kTriangleSizeAt = 24;     // u32 sizeof(KdTriangle)
inline constexpr std::size_t kWatertightSizeAt = 28;   // u32 sizeof(WatertightTriangle)
inline constexpr std::size_t kFileSizeAt = 32;         // u64
inline constexpr std::size_t kFlagsAt = 40;            // u32, then u32 reserved
inline constexpr std::size_t kMeshHashAt = 48;         // u64
inline constexpr std::size_t kMeshFloatsAt = 56;       // u64
inline constexpr std::size_t kMeshIndicesAt = 64;      // u64
inline constexpr std::size_t kOptionsAt = 72;          // 4 x f32, then u64 reserved
inline constexpr std::size_t kNodeCountAt = 96;        // u64
inline constexpr std::size_t kTriangleCountAt = 104;   // u64
inline constexpr std::size_t kReferenceCountAt = 112;  // u64
inline constexpr std::size_t kWatertightCountAt = 120; // u64
inline constexpr std::size_t kBoundsAt = 128;          // 6 x f32: lo, hi
inline constexpr std::size_t kClipBoundsAt = 152;      // 6 x f32
inline constexpr std::size_t kCoordinateScaleAt = 176; // f32, then u32 reserved
inline constexpr std::size_t kReportAt = 184;          // the report, 160 bytes
inline constexpr std::size_t kReportEnd = 344;         // zero bytes up to kHeaderSize
} // namespace saved

/// Where the writer puts its bytes.
class ByteSink {
  public:
    virtual ~ByteSink() = default;
    /// Appends `size` bytes; throws kdpack::Error (io) when it cannot.
    virtual void write(const void* data, std::size_t size) = 0;
};

/// Where the reader gets its bytes.
class ByteSource {
  public:
    virtual ~ByteSource() = default;
    /// The number of bytes the source holds.
    virtual std::uint64_t size() const = 0;
    /// Reads the next `size` bytes; false when fewer are left (or on a read error, which
    /// throws kdpack::Error (io) instead where the source can tell).
    virtual bool read(void* data, std::size_t size) = 0;
};

/// The writer and reader of the format (friends of KdTree).
struct KdTreeIo {
    /// Writes `tree` built with `options` from the mesh of digest `mesh`.
    static void write(const KdTree& tree, const KdBuildOptions& options, const MeshDigest& mesh,
                      ByteSink& out);
    /// Reads and checks a saved tree. `name` prefixes error messages. Throws kdpack::Error:
    /// invalid_file for anything that is not a consistent saved tree of this version,
    /// out_of_memory when its arrays cannot be allocated, io for a read error.
    static SavedTree read(ByteSource& in, const std::string& name);
};

/// The saved bytes of `tree` in memory (tests, fuzz seeds).
std::vector<std::byte> save_kd_tree(const KdTree& tree, const KdBuildOptions& options,
                                    const MeshDigest& mesh);
/// Writes the saved bytes of `tree` to `path`; throws kdpack::Error (io) when it cannot.
void save_kd_tree(const KdTree& tree, const KdBuildOptions& options, const MeshDigest& mesh,
                  const std::filesystem::path& path);
/// The saved tree in `bytes` (KdTreeIo::read).
SavedTree load_kd_tree(std::span<const std::byte> bytes);
/// The saved tree in the file `path` (KdTreeIo::read; io when it cannot be opened or read).
SavedTree load_kd_tree(const std::filesystem::path& path);

/// The checksum a file of `bytes` must end with: XXH64 (seed 0) of all bytes but the last 8.
/// For tests and the fuzzer, which patch a field and then reseal the file.
std::uint64_t saved_checksum(std::span<const std::byte> bytes);

/// Throws kdpack::Error (stale_file), naming what differs, unless `saved` was built from
/// `mesh` with the tree-shaping fields of `options` and the watertight mode `watertight`.
void require_same_source(const SavedTree& saved, const MeshView& mesh,
                         const KdBuildOptions& options, bool watertight, const std::string& name);

} // namespace kdpack::detail
