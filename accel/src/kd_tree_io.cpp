// Saved kd-trees: writing, reading and checking the format of kd_tree_io.hpp
// (docs/data_layout.md, "Saved trees").
#include "kd_tree_io.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <system_error>
#include <utility>

#include "hash64.hpp"
#include "kd_build_tree.hpp"
#include "kdpack/error.hpp"

namespace kdpack::detail {

static_assert(std::endian::native == std::endian::little,
              "the saved-tree format is written and read by little-endian machines");
static_assert(sizeof(KdNode) == 8 && sizeof(KdTriangle) == 48 && sizeof(WatertightTriangle) == 56,
              "the arrays are saved as they lie in memory, without padding");
static_assert(saved::kReportEnd <= saved::kHeaderSize &&
              saved::kHeaderSize % saved::kArrayAlignment == 0);

namespace {

using Header = std::array<unsigned char, saved::kHeaderSize>;

template <class T>
void put(Header& header, std::size_t at, T value) {
    std::memcpy(header.data() + at, &value, sizeof value);
}

template <class T>
T get(const Header& header, std::size_t at) {
    T value;
    std::memcpy(&value, header.data() + at, sizeof value);
    return value;
}

void put_box(Header& header, std::size_t at, const Box3& box) {
    const float v[6] = {box.lo.x, box.lo.y, box.lo.z, box.hi.x, box.hi.y, box.hi.z};
    std::memcpy(header.data() + at, v, sizeof v);
}

Box3 get_box(const Header& header, std::size_t at) {
    float v[6];
    std::memcpy(v, header.data() + at, sizeof v);
    return {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
}

constexpr std::uint32_t byte_swapped(std::uint32_t v) {
    return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

/// Bytes of zero padding after an array of `bytes` bytes.
std::size_t padding_after(std::uint64_t bytes) {
    return static_cast<std::size_t>(-bytes % saved::kArrayAlignment);
}

constexpr unsigned char kZeros[saved::kArrayAlignment] = {};

/// The report's fields, in the order the format stores them from saved::kReportAt.
void put_report(Header& h, const KdBuildReport& r) {
    std::size_t at = saved::kReportAt;
    const auto u64 = [&](std::size_t v) {
        put<std::uint64_t>(h, at, v);
        at += 8;
    };
    const auto f64 = [&](double v) {
        put<double>(h, at, v);
        at += 8;
    };
    for (const std::size_t v : {r.triangles.input, r.triangles.kept, r.triangles.zero_area,
                                r.triangles.non_finite, r.triangles.out_of_range})
        u64(v);
    put<std::int32_t>(h, at, r.max_depth_limit);
    put<std::int32_t>(h, at + 4, r.max_depth);
    at += 8;
    for (const std::size_t v : {r.nodes, r.leaves, r.empty_leaves, r.references})
        u64(v);
    for (const double v :
         {r.avg_leaf_depth, r.references_per_triangle, r.triangles_per_leaf, r.sah_cost})
        f64(v);
    for (const std::size_t v :
         {r.node_bytes, r.triangle_bytes, r.reference_bytes, r.watertight_bytes, r.bytes})
        u64(v);
    f64(r.bytes_per_triangle);
}

KdBuildReport get_report(const Header& h) {
    KdBuildReport r;
    std::size_t at = saved::kReportAt;
    const auto u64 = [&](std::size_t& v) {
        v = static_cast<std::size_t>(get<std::uint64_t>(h, at));
        at += 8;
    };
    const auto f64 = [&](double& v) {
        v = get<double>(h, at);
        at += 8;
    };
    for (std::size_t* v : {&r.triangles.input, &r.triangles.kept, &r.triangles.zero_area,
                           &r.triangles.non_finite, &r.triangles.out_of_range})
        u64(*v);
    r.max_depth_limit = get<std::int32_t>(h, at);
    r.max_depth = get<std::int32_t>(h, at + 4);
    at += 8;
    for (std::size_t* v : {&r.nodes, &r.leaves, &r.empty_leaves, &r.references})
        u64(*v);
    for (double* v :
         {&r.avg_leaf_depth, &r.references_per_triangle, &r.triangles_per_leaf, &r.sah_cost})
        f64(*v);
    for (std::size_t* v :
         {&r.node_bytes, &r.triangle_bytes, &r.reference_bytes, &r.watertight_bytes, &r.bytes})
        u64(*v);
    f64(r.bytes_per_triangle);
    return r;
}

/// Throws the invalid_file error of the file `name`.
[[noreturn]] void fail(const std::string& name, const std::string& what) {
    throw Error(ErrorCode::invalid_file, "saved tree '" + name + "': " + what);
}

std::string str(std::uint64_t v) {
    return std::to_string(v);
}

/// Whether the bytes [from, to) of the header are zero.
bool zero_bytes(const Header& header, std::size_t from, std::size_t to) {
    for (std::size_t i = from; i < to; ++i)
        if (header[i] != 0) return false;
    return true;
}

/// The array counts a header declares, checked against the file's length: every array must
/// fit in the file before any is allocated, whatever the counts say.
struct Counts {
    std::uint64_t nodes, triangles, references, watertight;
};

Counts check_sizes(const Header& h, std::uint64_t file_size, const std::string& name) {
    const Counts c{get<std::uint64_t>(h, saved::kNodeCountAt),
                   get<std::uint64_t>(h, saved::kTriangleCountAt),
                   get<std::uint64_t>(h, saved::kReferenceCountAt),
                   get<std::uint64_t>(h, saved::kWatertightCountAt)};
    std::uint64_t expected = saved::kHeaderSize + saved::kChecksumSize;
    const std::pair<std::uint64_t, std::uint64_t> arrays[] = {
        {c.nodes, sizeof(KdNode)},
        {c.triangles, sizeof(KdTriangle)},
        {c.references, 4},
        {c.watertight, sizeof(WatertightTriangle)}};
    for (const auto& [count, size] : arrays) {
        // Checked one array at a time against the file's length, so that the sum below
        // cannot overflow.
        if (count > file_size / size)
            fail(name, "its counts (" + str(c.nodes) + " nodes, " + str(c.triangles) +
                           " triangles, " + str(c.references) + " references, " +
                           str(c.watertight) + " watertight triangles) do not fit in its " +
                           str(file_size) + " bytes");
        expected += count * size + padding_after(count * size);
    }
    if (expected != file_size)
        fail(name, "its counts need " + str(expected) + " bytes, the file has " + str(file_size));
    return c;
}

/// Resizes `out` to `count` elements and fills it from `in` (with the padding that follows),
/// adding every byte to `hash`.
template <class T>
void read_array(ByteSource& in, Hash64& hash, AlignedVector<T>& out, std::uint64_t count,
                const std::string& name) {
    out.resize(static_cast<std::size_t>(count));
    const std::size_t bytes = out.size() * sizeof(T);
    unsigned char pad[saved::kArrayAlignment];
    const std::size_t pad_size = padding_after(bytes);
    if (!in.read(out.data(), bytes) || !in.read(pad, pad_size))
        fail(name, "truncated while reading its arrays");
    hash.update(out.data(), bytes);
    hash.update(pad, pad_size);
}

/// The content checks that keep every traversal inside the arrays (and the report honest):
/// see the file comment of kd_tree_io.hpp.
/// Bit for bit: the builder copies the plane from the terms.
bool same_plane(const TrianglePlane& plane, const PrecomputedTriangle& terms) {
    const auto bits = [](float v) { return std::bit_cast<std::uint32_t>(v); };
    return bits(plane.n_u) == bits(terms.n_u) && bits(plane.n_v) == bits(terms.n_v) &&
           bits(plane.n_d) == bits(terms.n_d) && plane.k == terms.k;
}

void check_tree(const KdTree& tree, const KdBuildReport& report, const MeshDigest& mesh,
                const std::string& name) {
    const auto nodes = tree.nodes();
    const auto triangles = tree.triangles();
    const auto references = tree.references();
    const auto watertight = tree.watertight_triangles();
    if (nodes.empty()) fail(name, "it has no root node");
    if (mesh.floats % 3 != 0 || mesh.indices % 3 != 0)
        fail(name, "its mesh lengths are not multiples of 3");
    const std::uint64_t mesh_triangles = mesh.indices / 3;
    for (std::size_t i = 0; i < triangles.size(); ++i) {
        const KdTriangle& t = triangles[i];
        // n_k is a triangle's non-zero normal component (infinite for a huge one), never NaN.
        if (t.terms.k > 2 || t.terms.prim >= mesh_triangles || !(t.n_k < 0.0f || t.n_k > 0.0f))
            fail(name, "triangle " + str(i) + " has projection axis " + str(t.terms.k) +
                           ", primitive " + str(t.terms.prim) + " of " + str(mesh_triangles) +
                           ", normal component " + std::to_string(t.n_k));
        if (tree.watertight() && watertight[i].prim != t.terms.prim)
            fail(name,
                 "watertight triangle " + str(i) + " is not the primitive of triangle " + str(i));
        // The watertight test indexes the ray by the plane's axis, and the builder copies the
        // plane from the triangle's terms: any other plane is a corrupt file.
        if (tree.watertight() && !same_plane(watertight[i].plane, t.terms))
            fail(name,
                 "watertight triangle " + str(i) + " has another plane than triangle " + str(i));
    }
    for (std::size_t r = 0; r < references.size(); ++r)
        if (references[r] >= triangles.size())
            fail(name, "reference " + str(r) + " names triangle " + str(references[r]) + " of " +
                           str(triangles.size()));

    // One pass in node order. The flattener places every child pair after its parent, so
    // requiring that rules out cycles, and by the time a node is visited every node that could
    // be its parent has been: a node no earlier node claimed is outside the tree, and a node
    // claimed twice has two parents. depth[i] is the depth of node i once claimed.
    constexpr unsigned char kUnclaimed = 0xff;
    static_assert(kKdMaxDepth < kUnclaimed);
    std::vector<unsigned char> depth(nodes.size(), kUnclaimed);
    depth[0] = 0;
    std::size_t leaves = 0, empty_leaves = 0;
    int max_depth = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        const KdNode node = nodes[i];
        if (depth[i] == kUnclaimed) fail(name, "node " + str(i) + " is not in the tree");
        if (node.is_leaf()) {
            if (std::uint64_t{node.first_reference()} + node.reference_count() > references.size())
                fail(name, "leaf " + str(i) + " references [" + str(node.first_reference()) +
                               ", +" + str(node.reference_count()) + ") of " +
                               str(references.size()));
            ++leaves;
            empty_leaves += node.reference_count() == 0 ? 1 : 0;
            max_depth = std::max(max_depth, int{depth[i]});
            continue;
        }
        const std::uint64_t pair = node.below_child();
        if (pair <= i || pair + 1 >= nodes.size())
            fail(name, "node " + str(i) + " has children " + str(pair) + " and " + str(pair + 1) +
                           " (they must follow it, among " + str(nodes.size()) + " nodes)");
        if (depth[pair] != kUnclaimed || depth[pair + 1] != kUnclaimed)
            fail(name, "node " + str(pair) + " or " + str(pair + 1) + " has two parents");
        if (!std::isfinite(node.split()))
            fail(name, "node " + str(i) + " splits at a non-finite position");
        if (depth[i] + 1 > kKdMaxDepth)
            fail(name, "it is deeper than " + str(kKdMaxDepth) + " levels");
        depth[pair] = depth[pair + 1] = static_cast<unsigned char>(depth[i] + 1);
    }

    // The report's counts are those of the arrays.
    const PrecomputeReport& t = report.triangles;
    const bool consistent =
        report.nodes == nodes.size() && report.leaves == leaves &&
        report.empty_leaves == empty_leaves && report.max_depth == max_depth &&
        report.references == references.size() && report.max_depth_limit >= 0 &&
        report.max_depth_limit <= kKdMaxDepth && t.input == mesh_triangles &&
        t.input == t.kept + t.zero_area + t.non_finite + t.out_of_range &&
        triangles.size() <= t.kept && report.node_bytes == nodes.size() * sizeof(KdNode) &&
        report.triangle_bytes == triangles.size() * sizeof(KdTriangle) &&
        report.reference_bytes == references.size() * 4 &&
        report.watertight_bytes == watertight.size() * sizeof(WatertightTriangle) &&
        report.bytes == report.node_bytes + report.triangle_bytes + report.reference_bytes +
                            report.watertight_bytes;
    if (!consistent) fail(name, "its build report does not match its arrays");

    const Box3 bounds = tree.bounds();
    const bool empty_box =
        std::bit_cast<std::array<float, 6>>(bounds) == std::bit_cast<std::array<float, 6>>(Box3{});
    bool finite_box = true;
    for (int a = 0; a < 3; ++a)
        finite_box = finite_box && std::isfinite(bounds.lo[a]) && std::isfinite(bounds.hi[a]) &&
                     bounds.lo[a] <= bounds.hi[a];
    const Box3 clip = clip_box(bounds);
    if (!(empty_box || finite_box) || (triangles.empty() != empty_box) ||
        std::bit_cast<std::array<float, 6>>(clip) !=
            std::bit_cast<std::array<float, 6>>(tree.clip_bounds()) ||
        std::bit_cast<std::uint32_t>(box_magnitude(clip)) !=
            std::bit_cast<std::uint32_t>(tree.coordinate_scale()))
        fail(name, "its bounds are inconsistent");
}

/// A ByteSink appending to a vector.
class MemorySink final : public ByteSink {
  public:
    void write(const void* data, std::size_t size) override {
        const auto* p = static_cast<const std::byte*>(data);
        bytes.insert(bytes.end(), p, p + size);
    }
    std::vector<std::byte> bytes;
};

class MemorySource final : public ByteSource {
  public:
    explicit MemorySource(std::span<const std::byte> bytes) : bytes_(bytes) {}
    std::uint64_t size() const override { return bytes_.size(); }
    bool read(void* data, std::size_t size) override {
        if (size > bytes_.size() - at_) return false;
        if (size > 0) std::memcpy(data, bytes_.data() + at_, size);
        at_ += size;
        return true;
    }

  private:
    std::span<const std::byte> bytes_;
    std::size_t at_ = 0;
};

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

std::string io_message(const std::string& action, const std::filesystem::path& path, int error) {
    return "cannot " + action + " saved tree '" + path.string() + "': " + std::strerror(error);
}

/// A ByteSink writing a file; the file is removed unless close() succeeds, so that a failed
/// save leaves nothing a later load could mistake for a tree (it would reject it anyway).
class FileSink final : public ByteSink {
  public:
    explicit FileSink(const std::filesystem::path& path)
        : path_(path), file_(std::fopen(path.c_str(), "wb")) {
        if (!file_) throw Error(ErrorCode::io, io_message("write", path_, errno));
    }
    FileSink(const FileSink&) = delete;
    FileSink& operator=(const FileSink&) = delete;
    ~FileSink() override {
        if (!file_) return;
        file_.reset();
        std::error_code ignored;
        std::filesystem::remove(path_, ignored);
    }
    void write(const void* data, std::size_t size) override {
        if (size > 0 && std::fwrite(data, 1, size, file_.get()) != size)
            throw Error(ErrorCode::io, io_message("write", path_, errno));
    }
    void close() {
        std::FILE* f = file_.release();
        if (std::fclose(f) != 0) {
            const int error = errno;
            std::error_code ignored;
            std::filesystem::remove(path_, ignored);
            throw Error(ErrorCode::io, io_message("write", path_, error));
        }
    }

  private:
    std::filesystem::path path_;
    File file_;
};

class FileSource final : public ByteSource {
  public:
    explicit FileSource(const std::filesystem::path& path)
        : path_(path), file_(std::fopen(path.c_str(), "rb")) {
        if (!file_) throw Error(ErrorCode::io, io_message("open", path_, errno));
        std::error_code ec;
        size_ = std::filesystem::file_size(path, ec);
        if (ec)
            throw Error(ErrorCode::io,
                        "cannot read saved tree '" + path_.string() + "': " + ec.message());
    }
    std::uint64_t size() const override { return size_; }
    bool read(void* data, std::size_t size) override {
        if (size == 0) return true;
        if (std::fread(data, 1, size, file_.get()) == size) return true;
        if (std::ferror(file_.get()) != 0)
            throw Error(ErrorCode::io, io_message("read", path_, errno));
        return false;
    }

  private:
    std::filesystem::path path_;
    File file_;
    std::uint64_t size_ = 0;
};

} // namespace

MeshDigest digest_mesh(const MeshView& mesh) {
    const std::uint64_t positions = Hash64::of(mesh.positions.data(), mesh.positions.size_bytes());
    return {Hash64::of(mesh.indices.data(), mesh.indices.size_bytes(), positions),
            mesh.positions.size(), mesh.indices.size()};
}

void KdTreeIo::write(const KdTree& tree, const KdBuildOptions& options, const MeshDigest& mesh,
                     ByteSink& out) {
    Header h{};
    std::memcpy(h.data() + saved::kMagicAt, saved::kMagic, sizeof saved::kMagic);
    put<std::uint32_t>(h, saved::kVersionAt, saved::kVersion);
    put<std::uint32_t>(h, saved::kByteOrderAt, saved::kByteOrderMark);
    put<std::uint32_t>(h, saved::kHeaderSizeAt, saved::kHeaderSize);
    put<std::uint32_t>(h, saved::kNodeSizeAt, sizeof(KdNode));
    put<std::uint32_t>(h, saved::kTriangleSizeAt, sizeof(KdTriangle));
    put<std::uint32_t>(h, saved::kWatertightSizeAt, sizeof(WatertightTriangle));
    put<std::uint32_t>(h, saved::kFlagsAt, tree.watertight_ ? saved::kWatertightFlag : 0u);
    put<std::uint64_t>(h, saved::kMeshHashAt, mesh.hash);
    put<std::uint64_t>(h, saved::kMeshFloatsAt, mesh.floats);
    put<std::uint64_t>(h, saved::kMeshIndicesAt, mesh.indices);
    const float shape[4] = {options.traversal_cost, options.intersection_cost, options.empty_bonus,
                            options.max_references_per_triangle};
    std::memcpy(h.data() + saved::kOptionsAt, shape, sizeof shape);
    put<std::uint64_t>(h, saved::kNodeCountAt, tree.nodes_.size());
    put<std::uint64_t>(h, saved::kTriangleCountAt, tree.triangles_.size());
    put<std::uint64_t>(h, saved::kReferenceCountAt, tree.references_.size());
    put<std::uint64_t>(h, saved::kWatertightCountAt, tree.watertight_triangles_.size());
    put_box(h, saved::kBoundsAt, tree.bounds_);
    put_box(h, saved::kClipBoundsAt, tree.clip_bounds_);
    put<float>(h, saved::kCoordinateScaleAt, tree.coordinate_scale_);
    // build_seconds is not saved: the same input must give the same bytes.
    put_report(h, tree.report_);
    const std::span<const std::byte> arrays[] = {
        std::as_bytes(std::span(tree.nodes_)), std::as_bytes(std::span(tree.triangles_)),
        std::as_bytes(std::span(tree.references_)),
        std::as_bytes(std::span(tree.watertight_triangles_))};
    std::uint64_t file_size = saved::kHeaderSize + saved::kChecksumSize;
    for (const auto& a : arrays)
        file_size += a.size() + padding_after(a.size());
    put<std::uint64_t>(h, saved::kFileSizeAt, file_size);

    Hash64 hash;
    const auto emit = [&](const void* data, std::size_t size) {
        out.write(data, size);
        hash.update(data, size);
    };
    emit(h.data(), h.size());
    for (const auto& a : arrays) {
        emit(a.data(), a.size());
        emit(kZeros, padding_after(a.size()));
    }
    const std::uint64_t checksum = hash.digest();
    out.write(&checksum, sizeof checksum);
}

SavedTree KdTreeIo::read(ByteSource& in, const std::string& name) {
    const std::uint64_t file_size = in.size();
    Header h{};
    const std::size_t head = file_size < h.size() ? static_cast<std::size_t>(file_size) : h.size();
    if (!in.read(h.data(), head)) fail(name, "truncated");
    if (std::memcmp(h.data(), saved::kMagic, std::min(head, sizeof saved::kMagic)) != 0)
        fail(name, "not a kdpack saved tree (no KDPKTREE magic)");
    if (head < h.size())
        fail(name, "truncated: " + str(file_size) + " bytes, shorter than the " +
                       str(saved::kHeaderSize) + "-byte header");
    const std::uint32_t order = get<std::uint32_t>(h, saved::kByteOrderAt);
    if (order == byte_swapped(saved::kByteOrderMark))
        fail(name, "written by a machine of the other byte order");
    if (order != saved::kByteOrderMark) fail(name, "bad byte-order mark");
    const std::uint32_t version = get<std::uint32_t>(h, saved::kVersionAt);
    if (version != saved::kVersion)
        fail(name, "format version " + str(version) + ", this kdpack reads version " +
                       str(saved::kVersion) + " (rebuild and save the tree again)");
    if (get<std::uint32_t>(h, saved::kHeaderSizeAt) != saved::kHeaderSize ||
        get<std::uint32_t>(h, saved::kNodeSizeAt) != sizeof(KdNode) ||
        get<std::uint32_t>(h, saved::kTriangleSizeAt) != sizeof(KdTriangle) ||
        get<std::uint32_t>(h, saved::kWatertightSizeAt) != sizeof(WatertightTriangle))
        fail(name, "its header or element sizes are not those of this version");
    const std::uint64_t declared = get<std::uint64_t>(h, saved::kFileSizeAt);
    if (declared > file_size)
        fail(name, "truncated: " + str(file_size) + " of " + str(declared) + " bytes");
    if (declared < file_size)
        fail(name,
             str(file_size - declared) + " bytes after its end (" + str(declared) + " bytes)");
    const Counts counts = check_sizes(h, file_size, name);

    SavedTree saved;
    KdTree& tree = saved.tree;
    Hash64 hash;
    hash.update(h.data(), h.size());
    try {
        read_array(in, hash, tree.nodes_, counts.nodes, name);
        read_array(in, hash, tree.triangles_, counts.triangles, name);
        read_array(in, hash, tree.references_, counts.references, name);
        read_array(in, hash, tree.watertight_triangles_, counts.watertight, name);
    } catch (const std::bad_alloc&) {
        throw Error(ErrorCode::out_of_memory,
                    "saved tree '" + name + "': cannot allocate its " + str(file_size) + " bytes");
    }
    std::uint64_t checksum = 0;
    if (!in.read(&checksum, sizeof checksum)) fail(name, "truncated before its checksum");
    if (checksum != hash.digest()) fail(name, "checksum mismatch: the file is corrupt");

    // From here on the bytes are the writer's: what remains is to check that it wrote a
    // consistent tree.
    const std::uint32_t flags = get<std::uint32_t>(h, saved::kFlagsAt);
    if ((flags & ~saved::kWatertightFlag) != 0) fail(name, "unknown flags " + str(flags));
    if (!zero_bytes(h, saved::kFlagsAt + 4, saved::kMeshHashAt) ||
        !zero_bytes(h, saved::kOptionsAt + 16, saved::kNodeCountAt) ||
        !zero_bytes(h, saved::kCoordinateScaleAt + 4, saved::kReportAt) ||
        !zero_bytes(h, saved::kReportEnd, saved::kHeaderSize))
        fail(name, "its reserved header bytes are not zero");
    tree.watertight_ = (flags & saved::kWatertightFlag) != 0;
    tree.geometry_starts_.push_back(0); // a saved tree is one geometry
    if (tree.watertight_ ? counts.watertight != counts.triangles : counts.watertight != 0)
        fail(name, "its watertight triangles do not match its triangles");
    saved.mesh = {get<std::uint64_t>(h, saved::kMeshHashAt),
                  get<std::uint64_t>(h, saved::kMeshFloatsAt),
                  get<std::uint64_t>(h, saved::kMeshIndicesAt)};
    float shape[4];
    std::memcpy(shape, h.data() + saved::kOptionsAt, sizeof shape);
    saved.options.traversal_cost = shape[0];
    saved.options.intersection_cost = shape[1];
    saved.options.empty_bonus = shape[2];
    saved.options.max_references_per_triangle = shape[3];
    try {
        validate_build_options(saved.options);
    } catch (const Error& e) {
        fail(name, std::string("its build options are out of range: ") + e.what());
    }
    tree.bounds_ = get_box(h, saved::kBoundsAt);
    tree.clip_bounds_ = get_box(h, saved::kClipBoundsAt);
    tree.coordinate_scale_ = get<float>(h, saved::kCoordinateScaleAt);
    tree.report_ = get_report(h);
    check_tree(tree, tree.report_, saved.mesh, name);
    saved.options.max_depth = tree.report_.max_depth_limit;
    return saved;
}

std::vector<std::byte> save_kd_tree(const KdTree& tree, const KdBuildOptions& options,
                                    const MeshDigest& mesh) {
    MemorySink sink;
    KdTreeIo::write(tree, options, mesh, sink);
    return std::move(sink.bytes);
}

void save_kd_tree(const KdTree& tree, const KdBuildOptions& options, const MeshDigest& mesh,
                  const std::filesystem::path& path) {
    FileSink sink(path);
    KdTreeIo::write(tree, options, mesh, sink);
    sink.close();
}

SavedTree load_kd_tree(std::span<const std::byte> bytes) {
    MemorySource source(bytes);
    return KdTreeIo::read(source, "(memory)");
}

SavedTree load_kd_tree(const std::filesystem::path& path) {
    FileSource source(path);
    return KdTreeIo::read(source, path.string());
}

std::uint64_t saved_checksum(std::span<const std::byte> bytes) {
    const std::size_t body =
        bytes.size() < saved::kChecksumSize ? 0 : bytes.size() - saved::kChecksumSize;
    return Hash64::of(bytes.data(), body);
}

void require_same_source(const SavedTree& saved, const MeshView& mesh,
                         const KdBuildOptions& options, bool watertight, const std::string& name) {
    const auto stale = [&](const std::string& what) {
        throw Error(ErrorCode::stale_file,
                    "saved tree '" + name + "' is stale: " + what + " (build it again)");
    };
    const MeshDigest digest = digest_mesh(mesh);
    if (digest.floats != saved.mesh.floats || digest.indices != saved.mesh.indices)
        stale("it was saved from a mesh of " + str(saved.mesh.floats / 3) + " vertices and " +
              str(saved.mesh.indices / 3) + " triangles, this one has " + str(digest.floats / 3) +
              " and " + str(digest.indices / 3));
    if (digest.hash != saved.mesh.hash)
        stale("this mesh's positions or indices differ from those it was saved from");
    if (watertight != saved.tree.watertight())
        stale(std::string("it was saved with watertight = ") +
              (saved.tree.watertight() ? "true" : "false"));
    const KdBuildOptions& s = saved.options;
    const std::pair<const char*, std::pair<float, float>> fields[] = {
        {"traversal_cost", {s.traversal_cost, options.traversal_cost}},
        {"intersection_cost", {s.intersection_cost, options.intersection_cost}},
        {"empty_bonus", {s.empty_bonus, options.empty_bonus}},
        {"max_references_per_triangle",
         {s.max_references_per_triangle, options.max_references_per_triangle}}};
    for (const auto& [field, values] : fields)
        if (values.first != values.second)
            stale(std::string("it was built with KdBuildOptions::") + field + " = " +
                  std::to_string(values.first) + ", not " + std::to_string(values.second));
    const KdBuildReport& report = saved.tree.report();
    const int limit = kd_depth_limit(report.triangles.kept, options);
    if (limit != report.max_depth_limit)
        stale("it was built with the depth limit " + std::to_string(report.max_depth_limit) +
              ", these options give " + std::to_string(limit));
}

} // namespace kdpack::detail
