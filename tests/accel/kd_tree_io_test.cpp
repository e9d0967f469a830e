// Saved trees (Scene::save, Scene::load): the format's hash against the reference XXH64, the
// same bytes for the same input, a loaded scene that answers every query form as the built
// one, and each error case: missing, unwritable, truncated, corrupt, foreign, inconsistent
// and stale files.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "hash64.hpp"
#include "kd_tree_io.hpp"
#include "kdpack/error.hpp"
#include "kdpack/scene.hpp"
#include "scene_test_support.hpp"

namespace kdpack {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::byte>;
using test::error_code_of;
using test::TestMesh;

/// A folder of its own for each test, removed afterwards.
class SavedTree : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("kdpack_saved_" + std::to_string(::getpid()) + "_" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path file(const std::string& name) const { return dir_ / name; }

  private:
    fs::path dir_;
};

Bytes read_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    const std::vector<char> chars{std::istreambuf_iterator<char>(in), {}};
    Bytes bytes(chars.size());
    std::memcpy(bytes.data(), chars.data(), chars.size());
    return bytes;
}

void write_bytes(const fs::path& path, const Bytes& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
}

template <class T>
T get(const Bytes& bytes, std::size_t at) {
    T value;
    std::memcpy(&value, bytes.data() + at, sizeof value);
    return value;
}

template <class T>
void put(Bytes& bytes, std::size_t at, T value) {
    std::memcpy(bytes.data() + at, &value, sizeof value);
}

/// Writes the right checksum into the last 8 bytes, as a writer of bad content would.
void reseal(Bytes& bytes) {
    put<std::uint64_t>(bytes, bytes.size() - 8, detail::saved_checksum(bytes));
}

/// The header and arrays of a saved file, to be changed and joined into a sealed file again.
struct Parts {
    Bytes header;
    std::vector<KdNode> nodes;
    std::vector<KdTriangle> triangles;
    std::vector<std::uint32_t> references;
    std::vector<WatertightTriangle> watertight;
};

template <class T>
std::vector<T> take(const Bytes& bytes, std::size_t& at, std::uint64_t count) {
    std::vector<T> out(count);
    if (count > 0) std::memcpy(out.data(), bytes.data() + at, count * sizeof(T));
    at += count * sizeof(T);
    at += -at % 64;
    return out;
}

template <class T>
void append(Bytes& bytes, const std::vector<T>& values) {
    const auto* p = reinterpret_cast<const std::byte*>(values.data());
    bytes.insert(bytes.end(), p, p + values.size() * sizeof(T));
    bytes.resize(bytes.size() + (-bytes.size() % 64));
}

Parts split(const Bytes& bytes) {
    namespace s = detail::saved;
    Parts p;
    p.header.assign(bytes.begin(), bytes.begin() + s::kHeaderSize);
    std::size_t at = s::kHeaderSize;
    p.nodes = take<KdNode>(bytes, at, get<std::uint64_t>(bytes, s::kNodeCountAt));
    p.triangles = take<KdTriangle>(bytes, at, get<std::uint64_t>(bytes, s::kTriangleCountAt));
    p.references = take<std::uint32_t>(bytes, at, get<std::uint64_t>(bytes, s::kReferenceCountAt));
    p.watertight =
        take<WatertightTriangle>(bytes, at, get<std::uint64_t>(bytes, s::kWatertightCountAt));
    return p;
}

/// The sealed file of `p`, counts and length updated (the report is left as it is).
Bytes join(const Parts& p) {
    namespace s = detail::saved;
    Bytes bytes = p.header;
    append(bytes, p.nodes);
    append(bytes, p.triangles);
    append(bytes, p.references);
    append(bytes, p.watertight);
    bytes.resize(bytes.size() + 8);
    put<std::uint64_t>(bytes, s::kNodeCountAt, p.nodes.size());
    put<std::uint64_t>(bytes, s::kTriangleCountAt, p.triangles.size());
    put<std::uint64_t>(bytes, s::kReferenceCountAt, p.references.size());
    put<std::uint64_t>(bytes, s::kWatertightCountAt, p.watertight.size());
    put<std::uint64_t>(bytes, s::kFileSizeAt, bytes.size());
    reseal(bytes);
    return bytes;
}

/// The error of loading `bytes` from memory (the reader every file goes through).
ErrorCode read_error(const Bytes& bytes, std::string* message = nullptr) {
    return error_code_of([&] { detail::load_kd_tree(std::span<const std::byte>(bytes)); }, message);
}

SceneOptions with_threads(int threads, bool watertight = false) {
    SceneOptions options;
    options.build.threads = threads;
    options.watertight = watertight;
    return options;
}

/// Whether two trees hold the same arrays, bounds and report (build time aside).
void expect_same_tree(const Scene& a, const Scene& b) {
    const KdTree& x = detail::scene_tree(a);
    const KdTree& y = detail::scene_tree(b);
    const auto same = [](auto p, auto q) {
        // memcmp of an empty array's null data() is undefined, even for 0 bytes.
        return p.size() == q.size() &&
               (p.empty() || std::memcmp(p.data(), q.data(), p.size_bytes()) == 0);
    };
    EXPECT_TRUE(same(x.nodes(), y.nodes()));
    EXPECT_TRUE(same(x.triangles(), y.triangles()));
    EXPECT_TRUE(same(x.references(), y.references()));
    EXPECT_TRUE(same(x.watertight_triangles(), y.watertight_triangles()));
    EXPECT_EQ(x.watertight(), y.watertight());
    const auto box_bits = [](const Box3& box) { return std::bit_cast<std::array<float, 6>>(box); };
    EXPECT_EQ(box_bits(x.bounds()), box_bits(y.bounds()));
    EXPECT_EQ(box_bits(x.clip_bounds()), box_bits(y.clip_bounds()));
    EXPECT_EQ(x.coordinate_scale(), y.coordinate_scale());
    KdBuildReport r = x.report(), s = y.report();
    r.build_seconds = s.build_seconds = 0.0;
    EXPECT_EQ(std::memcmp(&r.triangles, &s.triangles, sizeof r.triangles), 0);
    EXPECT_EQ(r.nodes, s.nodes);
    EXPECT_EQ(r.leaves, s.leaves);
    EXPECT_EQ(r.empty_leaves, s.empty_leaves);
    EXPECT_EQ(r.max_depth, s.max_depth);
    EXPECT_EQ(r.max_depth_limit, s.max_depth_limit);
    EXPECT_EQ(r.avg_leaf_depth, s.avg_leaf_depth);
    EXPECT_EQ(r.references, s.references);
    EXPECT_EQ(r.references_per_triangle, s.references_per_triangle);
    EXPECT_EQ(r.triangles_per_leaf, s.triangles_per_leaf);
    EXPECT_EQ(r.sah_cost, s.sah_cost);
    EXPECT_EQ(r.bytes, s.bytes);
    EXPECT_EQ(r.watertight_bytes, s.watertight_bytes);
    EXPECT_EQ(r.bytes_per_triangle, s.bytes_per_triangle);
}

/// A mesh small enough to flip every byte of its file, with shared vertices.
TestMesh small_mesh() {
    TestMesh mesh = test::icosphere(1);
    mesh.name = "icosphere";
    return mesh;
}

// --- The hash ------------------------------------------------------------------------------

TEST(Hash64, MatchesReferenceXxh64) {
    // Digests of the reference implementation (libxxhash 0.8.1).
    std::vector<unsigned char> ramp(768);
    for (std::size_t i = 0; i < ramp.size(); ++i)
        ramp[i] = static_cast<unsigned char>(i);
    EXPECT_EQ(detail::Hash64::of("", 0), 0xef46db3751d8e999u);
    EXPECT_EQ(detail::Hash64::of("a", 1), 0xd24ec4f1a98c6e5bu);
    EXPECT_EQ(detail::Hash64::of("abc", 3), 0x44bc2cf5ad770999u);
    EXPECT_EQ(detail::Hash64::of("kdpack", 6), 0xc6a068f90ccade95u);
    EXPECT_EQ(detail::Hash64::of(ramp.data(), 100), 0x6ac1e58032166597u);
    EXPECT_EQ(detail::Hash64::of(ramp.data(), 100, 12345), 0x028ba1ae2de4de27u);
    EXPECT_EQ(detail::Hash64::of(ramp.data(), 768, 0x9E3779B97F4A7C15u), 0x919e1c789d522e91u);
}

TEST(Hash64, PiecesGiveTheDigestOfTheWhole) {
    std::vector<unsigned char> data(200);
    for (std::size_t i = 0; i < data.size(); ++i)
        data[i] = static_cast<unsigned char>(i * 37 + 11);
    const std::uint64_t whole = detail::Hash64::of(data.data(), data.size(), 7);
    for (std::size_t cut = 0; cut <= data.size(); ++cut) {
        detail::Hash64 hash(7);
        hash.update(data.data(), cut);
        EXPECT_EQ(hash.digest(), detail::Hash64::of(data.data(), cut, 7)) << cut;
        hash.update(data.data() + cut, data.size() - cut);
        EXPECT_EQ(hash.digest(), whole) << "cut at " << cut;
    }
    for (std::size_t piece = 1; piece <= 40; ++piece) {
        detail::Hash64 hash(7);
        for (std::size_t at = 0; at < data.size(); at += piece)
            hash.update(data.data() + at, std::min(piece, data.size() - at));
        EXPECT_EQ(hash.digest(), whole) << "pieces of " << piece;
    }
}

TEST(Hash64, MeshDigestSeesEveryPositionAndIndexBit) {
    const TestMesh mesh = small_mesh();
    const detail::MeshDigest digest = detail::digest_mesh(mesh.view());
    EXPECT_EQ(digest.floats, mesh.positions.size());
    EXPECT_EQ(digest.indices, mesh.indices.size());
    TestMesh moved = mesh;
    moved.positions[7] = std::nextafter(moved.positions[7], kInfinity);
    EXPECT_NE(detail::digest_mesh(moved.view()).hash, digest.hash);
    TestMesh swapped = mesh;
    std::swap(swapped.indices[3], swapped.indices[4]);
    EXPECT_NE(detail::digest_mesh(swapped.view()).hash, digest.hash);
    // The same bytes split differently between the buffers are another mesh.
    const std::vector<float> floats(6, 0.0f);
    const std::vector<std::uint32_t> none, zeros(6, 0);
    EXPECT_NE(detail::digest_mesh({floats, none}).hash, detail::digest_mesh({{}, zeros}).hash);
}

// --- Determinism and round trips -----------------------------------------------------------

TEST_F(SavedTree, SameMeshAndOptionsGiveTheSameBytes) {
    const TestMesh mesh = test::random_soup(4000, 11);
    for (const bool watertight : {false, true}) {
        // Different thread counts and ISAs: neither is part of the file.
        SceneOptions one = with_threads(1, watertight), all = with_threads(0, watertight);
        one.isa = Isa::scalar;
        const Scene a(mesh.view(), one), b(mesh.view(), all);
        a.save(file("a"));
        b.save(file("b"));
        const Bytes x = read_bytes(file("a")), y = read_bytes(file("b"));
        ASSERT_GT(x.size(), detail::saved::kHeaderSize);
        EXPECT_EQ(x, y) << "watertight " << watertight;
        EXPECT_EQ(detail::save_kd_tree(detail::scene_tree(a), one.build,
                                       detail::digest_mesh(mesh.view())),
                  x);
    }
}

TEST_F(SavedTree, LoadedSceneHoldsTheBuiltTree) {
    const TestMesh mesh = test::random_soup(3000, 5);
    for (const bool watertight : {false, true}) {
        const SceneOptions options = with_threads(0, watertight);
        const Scene built(mesh.view(), options);
        built.save(file("tree"));
        const Scene loaded = Scene::load(file("tree"), mesh.view(), options);
        expect_same_tree(built, loaded);
        EXPECT_EQ(loaded.report().build_seconds, 0.0);
        EXPECT_EQ(loaded.watertight(), watertight);
        EXPECT_EQ(loaded.isa(), built.isa());
        // A loaded scene saves the file it came from.
        loaded.save(file("again"));
        EXPECT_EQ(read_bytes(file("again")), read_bytes(file("tree")));
    }
}

TEST_F(SavedTree, EmptyMeshRoundTrips) {
    const Scene built{MeshView{}};
    built.save(file("empty"));
    const Scene loaded = Scene::load(file("empty"), MeshView{});
    expect_same_tree(built, loaded);
    EXPECT_TRUE(loaded.bounds().empty());
    Ray ray = Ray::half_line({0, 0, 0}, {1, 0, 0});
    Hit hit;
    EXPECT_FALSE(loaded.intersect(ray, hit));
    EXPECT_FALSE(loaded.occluded(ray));
}

/// Every query form of `loaded` against `built` (bit for bit) and single rays against brute
/// force, on random rays and rays in the tree's split planes.
void expect_same_answers(const Scene& built, const Scene& loaded, const test::BruteForce& reference,
                         std::uint32_t seed) {
    std::vector<Ray> rays = test::random_rays(built.bounds(), 2000, seed);
    const std::vector<Ray> planar = test::split_plane_rays(built, 256, seed + 1, 4);
    rays.insert(rays.end(), planar.begin(), planar.end());

    std::size_t hits = 0;
    for (const Ray& ray : rays) {
        Ray a = ray, b = ray;
        Hit ha, hb;
        const bool hit_a = built.intersect(a, ha), hit_b = loaded.intersect(b, hb);
        ASSERT_EQ(hit_a, hit_b);
        EXPECT_EQ(std::memcmp(&ha, &hb, sizeof ha), 0);
        EXPECT_EQ(built.occluded(ray), loaded.occluded(ray));
        if (!loaded.watertight()) {
            EXPECT_TRUE(test::same_closest_hit(reference, ray, hb, reference.closest(ray)));
        }
        hits += hit_b;
    }
    EXPECT_GT(hits, rays.size() / 10);

    const auto packets = [&]<int W>() {
        const std::size_t count = rays.size() / W;
        std::vector<RayPacket<W>> ra(count), rb;
        std::vector<HitPacket<W>> ha(count), hb;
        std::vector<int> valid(count * W);
        for (std::size_t m = 0; m < count; ++m) {
            test::poison(ra[m], ha[m], static_cast<std::uint32_t>(m));
            clear_hits(ha[m]);
            for (int i = 0; i < W; ++i) {
                set_ray(ra[m], i, rays[m * W + i]);
                valid[m * W + i] = (m + i) % 5 == 0 ? 0 : -1;
            }
        }
        rb = ra;
        hb = ha;
        // One packet at a time, then as groups, then occlusion.
        for (std::size_t m = 0; m < count; ++m) {
            const std::span<const int, std::size_t(W)> v(valid.data() + m * W, W);
            built.intersect(ra[m], ha[m], v);
            loaded.intersect(rb[m], hb[m], v);
        }
        built.intersect(std::span(ra), std::span(ha), valid);
        loaded.intersect(std::span(rb), std::span(hb), valid);
        built.occluded(std::span(ra), valid);
        loaded.occluded(std::span(rb), valid);
        for (std::size_t m = 0; m < count; ++m)
            for (int i = 0; i < W; ++i)
                EXPECT_TRUE(test::same_lane(ra[m], ha[m], rb[m], hb[m], i))
                    << "W " << W << " packet " << m << " lane " << i;
    };
    packets.template operator()<4>();
    packets.template operator()<8>();
    packets.template operator()<16>();

    std::vector<Hit> sa(rays.size()), sb(rays.size());
    std::vector<std::uint8_t> oa(rays.size()), ob(rays.size());
    built.intersect(rays, sa);
    loaded.intersect(rays, sb);
    built.occluded(rays, oa);
    loaded.occluded(rays, ob);
    EXPECT_EQ(std::memcmp(sa.data(), sb.data(), sa.size() * sizeof(Hit)), 0);
    EXPECT_EQ(oa, ob);
}

TEST_F(SavedTree, LoadedSceneAnswersEveryQueryAsTheBuiltOne) {
    const TestMesh meshes[] = {test::random_soup(3000, 21), test::icosphere(3), test::cube_grid(4)};
    for (const TestMesh& mesh : meshes) {
        const test::BruteForce reference(mesh.view());
        for (const bool watertight : {false, true}) {
            Scene(mesh.view(), with_threads(0, watertight)).save(file("tree"));
            for (const Isa isa : test::runnable_isas()) {
                SCOPED_TRACE(mesh.name + (watertight ? " watertight " : " ") +
                             std::string(isa_name(isa)));
                SceneOptions options = with_threads(0, watertight);
                options.isa = isa;
                const Scene built(mesh.view(), options);
                const Scene loaded = Scene::load(file("tree"), mesh.view(), options);
                EXPECT_EQ(loaded.isa(), isa);
                expect_same_answers(built, loaded, reference, 77);
            }
        }
    }
}

// --- Errors --------------------------------------------------------------------------------

TEST_F(SavedTree, MissingUnreadableAndUnwritablePathsAreIoErrors) {
    const TestMesh mesh = small_mesh();
    const Scene scene(mesh.view());
    std::string message;
    EXPECT_EQ(error_code_of([&] { Scene::load(file("absent"), mesh.view()); }, &message),
              ErrorCode::io);
    EXPECT_NE(message.find("absent"), std::string::npos) << message;
    fs::create_directories(file("folder"));
    EXPECT_EQ(error_code_of([&] { Scene::load(file("folder"), mesh.view()); }), ErrorCode::io);
    EXPECT_EQ(error_code_of([&] { scene.save(file("no/such/folder/tree")); }), ErrorCode::io);
    EXPECT_EQ(error_code_of([&] { scene.save(file("folder")); }), ErrorCode::io);
    EXPECT_TRUE(fs::is_directory(file("folder")));
}

TEST_F(SavedTree, SceneWithoutAMeshCannotBeSaved) {
    EXPECT_EQ(error_code_of([&] { Scene().save(file("tree")); }), ErrorCode::invalid_argument);
    const TestMesh mesh = small_mesh();
    Scene scene(mesh.view());
    const Scene moved = std::move(scene);
    EXPECT_EQ(error_code_of([&] { scene.save(file("tree")); }), ErrorCode::invalid_argument);
    EXPECT_FALSE(fs::exists(file("tree")));
    moved.save(file("tree"));
    EXPECT_TRUE(fs::exists(file("tree")));
}

TEST_F(SavedTree, TruncatedOrExtendedFilesAreInvalid) {
    const TestMesh mesh = small_mesh();
    Scene(mesh.view()).save(file("tree"));
    const Bytes bytes = read_bytes(file("tree"));
    for (std::size_t length = 0; length < bytes.size(); ++length) {
        const Bytes cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(length));
        EXPECT_EQ(read_error(cut), ErrorCode::invalid_file) << "cut at " << length;
    }
    Bytes longer = bytes;
    longer.push_back(std::byte{0});
    std::string message;
    EXPECT_EQ(read_error(longer, &message), ErrorCode::invalid_file);
    EXPECT_NE(message.find("after its end"), std::string::npos) << message;
    // Through the file API as well.
    write_bytes(file("cut"), Bytes(bytes.begin(), bytes.begin() + 1000));
    EXPECT_EQ(error_code_of([&] { Scene::load(file("cut"), mesh.view()); }, &message),
              ErrorCode::invalid_file);
    EXPECT_NE(message.find("truncated"), std::string::npos) << message;
}

TEST_F(SavedTree, EveryCorruptByteIsCaught) {
    const TestMesh mesh = small_mesh();
    for (const bool watertight : {false, true}) {
        Scene(mesh.view(), with_threads(0, watertight)).save(file("tree"));
        const Bytes bytes = read_bytes(file("tree"));
        std::size_t checksum_errors = 0;
        for (std::size_t at = 0; at < bytes.size(); ++at) {
            Bytes bad = bytes;
            bad[at] ^= std::byte{0x10};
            std::string message;
            ASSERT_EQ(read_error(bad, &message), ErrorCode::invalid_file) << "byte " << at;
            checksum_errors += message.find("checksum") != std::string::npos;
        }
        // Everything past the fields read before the checksum is caught by it.
        EXPECT_GT(checksum_errors, bytes.size() - detail::saved::kHeaderSize);
    }
    // And through the file API.
    Bytes bad = read_bytes(file("tree"));
    bad[bad.size() / 2] ^= std::byte{1};
    write_bytes(file("bad"), bad);
    std::string message;
    EXPECT_EQ(error_code_of([&] { Scene::load(file("bad"), mesh.view(), with_threads(0, true)); },
                            &message),
              ErrorCode::invalid_file);
    EXPECT_NE(message.find("checksum"), std::string::npos) << message;
}

TEST_F(SavedTree, ForeignFilesVersionsAndByteOrdersAreInvalid) {
    namespace s = detail::saved;
    const TestMesh mesh = small_mesh();
    const Bytes bytes = detail::save_kd_tree(detail::scene_tree(Scene(mesh.view())), {},
                                             detail::digest_mesh(mesh.view()));
    std::string message;

    const std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n";
    Bytes foreign(ply.size());
    std::memcpy(foreign.data(), ply.data(), ply.size());
    EXPECT_EQ(read_error(foreign, &message), ErrorCode::invalid_file);
    EXPECT_NE(message.find("not a kdpack saved tree"), std::string::npos) << message;

    Bytes magic = bytes;
    magic[3] = std::byte{'X'};
    reseal(magic);
    EXPECT_EQ(read_error(magic, &message), ErrorCode::invalid_file);
    EXPECT_NE(message.find("magic"), std::string::npos) << message;

    Bytes version = bytes;
    put<std::uint32_t>(version, s::kVersionAt, s::kVersion + 1);
    reseal(version);
    EXPECT_EQ(read_error(version, &message), ErrorCode::invalid_file);
    EXPECT_NE(message.find("format version " + std::to_string(s::kVersion + 1)), std::string::npos)
        << message;

    Bytes order = bytes;
    put<std::uint32_t>(order, s::kByteOrderAt, 0x04030201u);
    reseal(order);
    EXPECT_EQ(read_error(order, &message), ErrorCode::invalid_file);
    EXPECT_NE(message.find("other byte order"), std::string::npos) << message;

    Bytes sizes = bytes;
    put<std::uint32_t>(sizes, s::kTriangleSizeAt, 44);
    reseal(sizes);
    EXPECT_EQ(read_error(sizes), ErrorCode::invalid_file);

    Bytes flags = bytes;
    put<std::uint32_t>(flags, s::kFlagsAt, 2);
    reseal(flags);
    EXPECT_EQ(read_error(flags, &message), ErrorCode::invalid_file);

    Bytes reserved = bytes;
    reserved[s::kHeaderSize - 1] = std::byte{1};
    reseal(reserved);
    EXPECT_EQ(read_error(reserved, &message), ErrorCode::invalid_file);
    EXPECT_NE(message.find("reserved"), std::string::npos) << message;
}

TEST_F(SavedTree, CountsThatDoNotFitTheFileAreInvalid) {
    namespace s = detail::saved;
    const TestMesh mesh = small_mesh();
    const Bytes bytes = detail::save_kd_tree(detail::scene_tree(Scene(mesh.view())), {},
                                             detail::digest_mesh(mesh.view()));
    std::string message;
    for (const std::size_t at :
         {s::kNodeCountAt, s::kTriangleCountAt, s::kReferenceCountAt, s::kWatertightCountAt}) {
        // 16 more elements are at least 64 more bytes, more than any padding absorbs.
        for (const std::uint64_t count :
             {std::uint64_t{1} << 62, std::uint64_t{1} << 33, get<std::uint64_t>(bytes, at) + 16}) {
            Bytes bad = bytes;
            put<std::uint64_t>(bad, at, count);
            reseal(bad);
            EXPECT_EQ(read_error(bad, &message), ErrorCode::invalid_file) << at;
            EXPECT_TRUE(message.find("do not fit") != std::string::npos ||
                        message.find("counts need") != std::string::npos)
                << message;
        }
    }
    // A file size that claims more than there is, or less.
    Bytes bad = bytes;
    put<std::uint64_t>(bad, s::kFileSizeAt, bytes.size() + 64);
    reseal(bad);
    EXPECT_EQ(read_error(bad, &message), ErrorCode::invalid_file);
    EXPECT_NE(message.find("truncated"), std::string::npos) << message;
}

/// Content a writer could seal with a right checksum but that no build makes.
TEST_F(SavedTree, InconsistentContentWithARightChecksumIsInvalid) {
    namespace s = detail::saved;
    const TestMesh mesh = test::random_soup(300, 3);
    const Bytes bytes =
        detail::save_kd_tree(detail::scene_tree(Scene(mesh.view(), with_threads(0, true))), {},
                             detail::digest_mesh(mesh.view()));
    ASSERT_EQ(join(split(bytes)), bytes);
    const Parts good = split(bytes);
    ASSERT_GT(good.nodes.size(), 3u);
    const auto inner = static_cast<std::size_t>(
        std::find_if(good.nodes.begin(), good.nodes.end(), [](KdNode n) { return !n.is_leaf(); }) -
        good.nodes.begin());
    const auto leaf = static_cast<std::size_t>(
        std::find_if(good.nodes.begin(), good.nodes.end(),
                     [](KdNode n) { return n.is_leaf() && n.reference_count() > 0; }) -
        good.nodes.begin());
    ASSERT_LT(leaf, good.nodes.size());
    const auto n = static_cast<std::uint32_t>(good.nodes.size());
    const auto refs = static_cast<std::uint32_t>(good.references.size());

    // Each case must be caught by its own check: the message names it.
    const auto expect_invalid = [&](const Parts& p, const char* what, const char* says) {
        std::string message;
        EXPECT_EQ(read_error(join(p), &message), ErrorCode::invalid_file) << what;
        EXPECT_NE(message.find(says), std::string::npos) << what << ": " << message;
    };
    Parts p = good;
    p.nodes[inner] = KdNode::inner(0, 0.5f, n - 1); // the above child would be node n
    expect_invalid(p, "child pair out of range", "has children");
    p = good;
    p.nodes[inner] = KdNode::inner(0, 0.5f, KdNode::kMaxField);
    expect_invalid(p, "child pair far out of range", "has children");
    p = good;
    p.nodes[inner] = KdNode::inner(1, 0.5f, 0); // its own parent: a cycle
    expect_invalid(p, "cycle", "must follow it");
    p = good;
    p.nodes[inner] =
        KdNode::inner(2, std::numeric_limits<float>::quiet_NaN(), good.nodes[inner].below_child());
    expect_invalid(p, "NaN split", "non-finite");
    p = good;
    p.nodes[leaf] = KdNode::leaf(refs - 1, 2);
    expect_invalid(p, "leaf past the references", "leaf");
    p = good;
    p.nodes[leaf] = KdNode::leaf(0xffffffffu, KdNode::kMaxField);
    expect_invalid(p, "leaf far past the references (32-bit overflow)", "leaf");
    p = good;
    p.references[0] = static_cast<std::uint32_t>(good.triangles.size());
    expect_invalid(p, "reference past the triangles", "names triangle");
    p = good;
    p.triangles[0].terms.k = 3;
    expect_invalid(p, "projection axis 3", "projection axis 3");
    p = good;
    p.triangles[2].n_k = 0.0f;
    expect_invalid(p, "zero normal component", "normal component");
    p = good;
    p.triangles[2].n_k = std::numeric_limits<float>::quiet_NaN();
    expect_invalid(p, "NaN normal component", "normal component");
    p = good;
    p.triangles[1].terms.prim = static_cast<std::uint32_t>(mesh.triangle_count());
    p.watertight[1].prim = p.triangles[1].terms.prim;
    expect_invalid(p, "primitive id past the mesh", "primitive");
    p = good;
    p.watertight[2].prim ^= 1;
    expect_invalid(p, "watertight triangle of another primitive", "is not the primitive");
    p = good;
    p.watertight.pop_back();
    expect_invalid(p, "fewer watertight triangles", "do not match its triangles");
    p = good;
    p.watertight[3].plane.k = 3;
    expect_invalid(p, "watertight plane axis 3", "another plane");
    p = good;
    p.watertight[4].plane.n_d = std::nextafter(p.watertight[4].plane.n_d, 1e30f);
    expect_invalid(p, "watertight plane moved", "another plane");
    p = good;
    ASSERT_FALSE(good.nodes[1].is_leaf());
    p.nodes[2] = KdNode::inner(0, 0.5f, good.nodes[1].below_child()); // node 1's children
    expect_invalid(p, "shared children", "two parents");
    p = good;
    p.nodes.push_back(KdNode());
    p.nodes.push_back(KdNode());
    expect_invalid(p, "nodes outside the tree", "not in the tree");
    p = good;
    p.nodes.clear();
    expect_invalid(p, "no root", "no root");

    // A chain of kKdMaxDepth + 1 inner nodes: deeper than the traversal stacks.
    p = good;
    p.nodes.assign(2 * (kKdMaxDepth + 1) + 1, KdNode());
    for (std::uint32_t level = 0; level <= kKdMaxDepth; ++level) {
        const std::uint32_t self = level == 0 ? 0 : 2 * level - 1;
        p.nodes[self] = KdNode::inner(0, 0.5f, 2 * level + 1);
    }
    std::string message;
    EXPECT_EQ(read_error(join(p), &message), ErrorCode::invalid_file);
    EXPECT_NE(message.find("deeper"), std::string::npos) << message;

    // A report that does not describe the arrays.
    Bytes report = bytes;
    put<std::uint64_t>(report, s::kReportAt + 48, n + 2); // report.nodes
    reseal(report);
    EXPECT_EQ(read_error(report, &message), ErrorCode::invalid_file);
    EXPECT_NE(message.find("report"), std::string::npos) << message;
    // Bounds that are not those the clip box derives from.
    Bytes box = bytes;
    put<float>(box, s::kClipBoundsAt, get<float>(box, s::kClipBoundsAt) - 1.0f);
    reseal(box);
    EXPECT_EQ(read_error(box, &message), ErrorCode::invalid_file);
    EXPECT_NE(message.find("bounds"), std::string::npos) << message;
    // The unchanged parts still load.
    EXPECT_NO_THROW(detail::load_kd_tree(std::span<const std::byte>(join(good))));
}

TEST_F(SavedTree, AnotherMeshOrOtherOptionsAreStale) {
    const TestMesh mesh = test::random_soup(500, 9);
    Scene(mesh.view()).save(file("tree"));
    const fs::path tree = file("tree");
    std::string message;
    const auto stale = [&](const MeshView& m, const SceneOptions& o) {
        return error_code_of([&] { Scene::load(tree, m, o); }, &message);
    };

    TestMesh moved = mesh;
    moved.positions[100] = std::nextafter(moved.positions[100], kInfinity);
    EXPECT_EQ(stale(moved.view(), {}), ErrorCode::stale_file);
    EXPECT_NE(message.find("positions or indices differ"), std::string::npos) << message;
    TestMesh renumbered = mesh;
    std::swap(renumbered.indices[0], renumbered.indices[1]);
    EXPECT_EQ(stale(renumbered.view(), {}), ErrorCode::stale_file);
    TestMesh bigger = mesh;
    bigger.add_triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    EXPECT_EQ(stale(bigger.view(), {}), ErrorCode::stale_file);
    EXPECT_NE(message.find("500 triangles"), std::string::npos) << message;

    SceneOptions o;
    o.watertight = true;
    EXPECT_EQ(stale(mesh.view(), o), ErrorCode::stale_file);
    EXPECT_NE(message.find("watertight"), std::string::npos) << message;
    o = {};
    o.build.traversal_cost = 15.0f;
    EXPECT_EQ(stale(mesh.view(), o), ErrorCode::stale_file);
    EXPECT_NE(message.find("traversal_cost"), std::string::npos) << message;
    o = {};
    o.build.max_references_per_triangle = kInfinity;
    EXPECT_EQ(stale(mesh.view(), o), ErrorCode::stale_file);
    o = {};
    o.build.max_depth = 5;
    EXPECT_EQ(stale(mesh.view(), o), ErrorCode::stale_file);
    EXPECT_NE(message.find("depth limit"), std::string::npos) << message;

    // Options that do not shape the tree, or give it the same depth limit, load it.
    o = {};
    o.build.threads = 1;
    o.build.max_memory_bytes = std::numeric_limits<std::size_t>::max();
    o.build.max_depth = Scene(mesh.view()).report().max_depth_limit;
    const Scene loaded = Scene::load(tree, mesh.view(), o);
    EXPECT_EQ(loaded.report().nodes, Scene(mesh.view()).report().nodes);
    // Out-of-range options are the constructor's error, whatever the file says.
    o = {};
    o.build.empty_bonus = 0.0f;
    EXPECT_EQ(stale(mesh.view(), o), ErrorCode::invalid_argument);

    // A watertight file loaded without the watertight option.
    Scene(mesh.view(), with_threads(0, true)).save(tree);
    EXPECT_EQ(stale(mesh.view(), {}), ErrorCode::stale_file);
}

TEST_F(SavedTree, StrictLoadRejectsWhatAStrictBuildRejects) {
    TestMesh mesh = test::random_soup(50, 4);
    mesh.add_triangle({0, 0, 0}, {std::numeric_limits<float>::quiet_NaN(), 0, 0}, {0, 1, 0});
    Scene(mesh.view()).save(file("tree"));
    SceneOptions strict;
    strict.strict = true;
    std::string built, loaded;
    EXPECT_EQ(error_code_of([&] { Scene(mesh.view(), strict); }, &built), ErrorCode::invalid_mesh);
    EXPECT_EQ(error_code_of([&] { Scene::load(file("tree"), mesh.view(), strict); }, &loaded),
              ErrorCode::invalid_mesh);
    EXPECT_EQ(built, loaded);
    EXPECT_EQ(Scene::load(file("tree"), mesh.view()).report().triangles.non_finite, 1u);
    // A clean mesh loads with strict.
    const TestMesh clean = test::random_soup(50, 4);
    Scene(clean.view()).save(file("clean"));
    EXPECT_NO_THROW(Scene::load(file("clean"), clean.view(), strict));
}

} // namespace
} // namespace kdpack
