// load_mesh(): every format and its .gz round-trips a small cube written here; every kind of
// broken file (missing, empty, truncated, malformed, garbage) is a kdpack::Error(io).
#include <gtest/gtest.h>

#include <cstdlib>
#include <functional>
#include <limits>
#include <utility>

#include "kdpack/error.hpp"
#include "kdpack/scene.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "kdpack_tools/random.hpp"
#include "test_files.hpp"

namespace kdpack::tools {
namespace {

namespace fs = std::filesystem;
using test::Bytes;

struct Format {
    std::string ext;
    std::function<Bytes()> make;
    int instances;    // copies of the cube in the file (glTF: two nodes)
    bool text;        // trailing white space may be cut without changing the content
    bool self_sizing; // the header declares the counts, so every truncation is detectable
};

const std::vector<Format>& formats() {
    static const std::vector<Format> all = {
        {".obj", test::cube_obj, 1, true, false},
        {".ply", test::cube_ply_ascii, 1, true, true},
        {".ply", test::cube_ply_binary, 1, false, true},
        {".off", test::cube_off, 1, true, true},
        {".gltf", test::cube_gltf, 2, true, true},
        {".glb", test::cube_glb, 2, false, true},
    };
    return all;
}

class MeshIo : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ =
            test::scratch_root() /
            ("kdpack_mesh_io_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
             "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path write(const std::string& name, const Bytes& bytes) const {
        const fs::path path = dir_ / name;
        test::write_bytes(path, bytes);
        return path;
    }

    /// Expects load_mesh to throw kdpack::Error(io) with the path in the message.
    static void expect_io_error(const fs::path& path, const std::string& context) {
        try {
            const Mesh mesh = load_mesh(path);
            ADD_FAILURE() << context << ": loaded " << describe(mesh) << " from " << path;
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::io) << context;
            EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos)
                << context << ": message lacks the path: " << e.what();
        }
    }

    fs::path dir_;
};

void expect_cube(const Mesh& mesh, int instances, const std::string& context) {
    const std::vector<std::uint32_t> triangles = test::cube_triangles();
    ASSERT_EQ(mesh.triangle_count(), instances * triangles.size() / 3) << context;
    EXPECT_EQ(mesh.name, "cube") << context;
    const MeshView view = mesh.view();
    for (int copy = 0; copy < instances; ++copy) {
        const float dx = 10.0f * static_cast<float>(copy);
        for (std::size_t t = 0; t < triangles.size() / 3; ++t) {
            for (int c = 0; c < 3; ++c) {
                const std::uint32_t v = triangles[3 * t + c];
                const Point3 expected{test::kCubePositions[3 * v] + dx,
                                      test::kCubePositions[3 * v + 1],
                                      test::kCubePositions[3 * v + 2]};
                EXPECT_EQ(view.corner(copy * triangles.size() / 3 + t, c), expected)
                    << context << " copy " << copy << " triangle " << t << " corner " << c;
            }
        }
    }
    const Box3 b = mesh.bounds();
    EXPECT_EQ(b.lo, (Point3{0, 0, 0})) << context;
    EXPECT_EQ(b.hi, (Point3{1.0f + 10.0f * static_cast<float>(instances - 1), 1, 1})) << context;
}

TEST_F(MeshIo, EveryFormatAndItsGzipRoundTripsTheCube) {
    for (const Format& f : formats()) {
        const Bytes raw = f.make();
        expect_cube(load_mesh(write("cube" + f.ext, raw)), f.instances, f.ext);
        expect_cube(load_mesh(write("cube" + f.ext + ".gz", test::gzip_bytes(raw))), f.instances,
                    f.ext + ".gz");
    }
}

TEST_F(MeshIo, ExtensionsAreCaseInsensitive) {
    expect_cube(load_mesh(write("cube.PLY.GZ", test::gzip_bytes(test::cube_ply_binary()))), 1,
                "upper case");
}

TEST_F(MeshIo, ConcatenatedGzipMembersAreOneStream) {
    const Bytes raw = test::cube_off();
    const std::size_t half = raw.size() / 2;
    Bytes gz = test::gzip_bytes(Bytes(raw.begin(), raw.begin() + half));
    const Bytes second = test::gzip_bytes(Bytes(raw.begin() + half, raw.end()));
    gz.insert(gz.end(), second.begin(), second.end());
    expect_cube(load_mesh(write("cube.off.gz", gz)), 1, "two gzip members");
}

TEST_F(MeshIo, MissingDirectoryAndUnsupportedPathsAreErrors) {
    expect_io_error(dir_ / "absent.ply", "missing file");
    expect_io_error(dir_ / "absent.obj.gz", "missing gz file");
    fs::create_directories(dir_ / "folder.obj");
    expect_io_error(dir_ / "folder.obj", "directory");
    expect_io_error(write("cube.stl", test::cube_obj()), "unsupported extension");
    expect_io_error(write("cube.gz", test::gzip_bytes(test::cube_obj())), ".gz without inner ext");
    expect_io_error(write("cube", test::cube_obj()), "no extension");
}

TEST_F(MeshIo, EmptyFilesAreErrors) {
    for (const Format& f : formats()) {
        expect_io_error(write("empty" + f.ext, {}), "empty " + f.ext);
        expect_io_error(write("empty" + f.ext + ".gz", {}), "empty " + f.ext + ".gz");
        expect_io_error(write("empty_inner" + f.ext + ".gz", test::gzip_bytes({})),
                        "gzip of nothing " + f.ext);
        expect_io_error(write("blank" + f.ext, test::bytes_of(" \n\n  \n")), "blank " + f.ext);
    }
}

TEST_F(MeshIo, BinaryGarbageIsAnError) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
        Rng rng(seed);
        Bytes garbage(64u << seed % 7);
        for (auto& b : garbage)
            b = static_cast<unsigned char>(rng.next_u64());
        for (const Format& f : formats()) {
            const std::string context = f.ext + " seed " + std::to_string(seed);
            expect_io_error(write("garbage" + f.ext, garbage), context);
            expect_io_error(write("garbage" + f.ext + ".gz", garbage), context + " as .gz");
            expect_io_error(write("garbage_inner" + f.ext + ".gz", test::gzip_bytes(garbage)),
                            context + " inside .gz");
        }
    }
}

TEST_F(MeshIo, GarbageAfterAValidMagicIsAnError) {
    Rng rng(99);
    Bytes tail(2048);
    for (auto& b : tail)
        b = static_cast<unsigned char>(rng.next_u64());
    for (const char* magic : {"ply\nformat binary_little_endian 1.0\nend_header\n", "OFF\n", "glTF",
                              "{", "v 1 2 3\n"}) {
        Bytes bytes = test::bytes_of(magic);
        bytes.insert(bytes.end(), tail.begin(), tail.end());
        for (const Format& f : formats())
            expect_io_error(write("magic" + f.ext, bytes), f.ext + " after magic '" + magic + "'");
    }
}

/// Every strict prefix of a file whose header declares its size is an error. Text formats may
/// lose trailing white space without changing meaning, so those prefixes are not cut.
TEST_F(MeshIo, EveryTruncationOfASelfSizingFormatIsAnError) {
    for (const Format& f : formats()) {
        if (!f.self_sizing) continue;
        const Bytes raw = f.make();
        std::size_t meaningful = raw.size();
        while (f.text && meaningful > 0 && std::isspace(raw[meaningful - 1]))
            --meaningful;
        for (std::size_t n = 1; n < meaningful; ++n)
            expect_io_error(write("cut" + f.ext, Bytes(raw.begin(), raw.begin() + n)),
                            f.ext + " cut to " + std::to_string(n) + " of " +
                                std::to_string(raw.size()) + " bytes");
    }
}

/// OBJ declares no counts, so a cut at a line boundary is a valid smaller file; a cut that
/// loses every face, or leaves a face pointing past the vertices, is an error.
TEST_F(MeshIo, TruncatedObjWithoutFacesIsAnError) {
    const std::string obj = test::text(test::cube_obj());
    const std::size_t first_face = obj.find("\nf ");
    for (std::size_t n = 1; n <= first_face; ++n)
        expect_io_error(write("cut.obj", test::bytes_of(obj.substr(0, n))),
                        "obj cut to " + std::to_string(n) + " bytes");
}

TEST_F(MeshIo, EveryTruncationOfAGzipStreamIsAnError) {
    for (const Format& f : formats()) {
        const Bytes gz = test::gzip_bytes(f.make());
        for (std::size_t n = 1; n < gz.size(); ++n)
            expect_io_error(write("cut" + f.ext + ".gz", Bytes(gz.begin(), gz.begin() + n)),
                            f.ext + ".gz cut to " + std::to_string(n) + " bytes");
    }
}

TEST_F(MeshIo, CorruptGzipDataIsAnError) {
    Bytes gz = test::gzip_bytes(test::cube_ply_binary());
    for (std::size_t i = 10; i < gz.size(); i += 7) {
        Bytes bad = gz;
        bad[i] ^= 0x5a;
        // Any flipped byte breaks the deflate data or its CRC-32 / length trailer.
        expect_io_error(write("flip.ply.gz", bad), "byte " + std::to_string(i) + " flipped");
    }
}

TEST_F(MeshIo, OutOfRangeIndicesAreErrors) {
    auto replace = [](std::string s, const std::string& from, const std::string& to) {
        const auto at = s.rfind(from);
        EXPECT_NE(at, std::string::npos) << from;
        return s.replace(at, from.size(), to);
    };
    const std::string obj = test::text(test::cube_obj());
    expect_io_error(write("bad.obj", test::bytes_of(replace(obj, "f 1 5 8 4", "f 1 5 9 4"))),
                    "obj index 9 of 8");
    expect_io_error(write("bad.obj", test::bytes_of(replace(obj, "f 1 5 8 4", "f 1 5 -9 4"))),
                    "obj relative index -9 of 8");
    expect_io_error(write("bad.obj", test::bytes_of(replace(obj, "f 1 5 8 4", "f 1 5 0 4"))),
                    "obj index 0 (OBJ counts from 1)");

    const std::string ply = test::text(test::cube_ply_ascii());
    expect_io_error(write("bad.ply", test::bytes_of(replace(ply, "4 0 4 7 3", "4 0 4 8 3"))),
                    "ascii ply index 8 of 8");
    expect_io_error(write("bad.ply", test::bytes_of(replace(ply, "4 0 4 7 3", "4 0 4 -1 3"))),
                    "ascii ply index -1");

    for (const std::int32_t bad_index : {8, -1, 1 << 30}) {
        Bytes bin = test::cube_ply_binary();
        std::memcpy(bin.data() + bin.size() - 4, &bad_index, 4); // the last face's last index
        expect_io_error(write("bad_bin.ply", bin), "binary ply index " + std::to_string(bad_index));
    }

    const std::string off = test::text(test::cube_off());
    expect_io_error(write("bad.off", test::bytes_of(replace(off, "4 0 4 7 3", "4 0 4 8 3"))),
                    "off index 8 of 8");
}

/// assimp's glTF importer drops a triangle with an out-of-range index (it only logs it), so
/// the loader cannot report it; what it must never do is emit the bad triangle.
TEST_F(MeshIo, GltfTriangleWithOutOfRangeIndexIsDroppedNotEmitted) {
    Bytes glb = test::cube_glb();
    const std::uint32_t nine = 9;
    std::memcpy(glb.data() + glb.size() - 4, &nine, 4); // the last index of the BIN chunk
    const Mesh mesh = load_mesh(write("bad.glb", glb));
    EXPECT_EQ(mesh.triangle_count(), 2u * 11u); // one triangle lost in each of the 2 instances
    for (const std::uint32_t i : mesh.indices)
        EXPECT_LT(i, mesh.vertex_count());
}

TEST_F(MeshIo, StructurallyMalformedFilesAreErrors) {
    const std::string ply = test::text(test::cube_ply_ascii());
    auto ply_with = [&](const std::string& from, const std::string& to) {
        std::string s = ply;
        s.replace(s.find(from), from.size(), to);
        return test::bytes_of(s);
    };
    expect_io_error(write("m.ply", ply_with("element vertex 8", "element vertex 80")),
                    "ply declares more vertices than it holds");
    expect_io_error(write("m.ply", ply_with("element face 6", "element face 60")),
                    "ply declares more faces than it holds");
    expect_io_error(write("m.ply", ply_with("format ascii", "format zip")), "ply unknown format");
    expect_io_error(write("m.ply", ply_with("end_header\n", "")), "ply without end_header");
    expect_io_error(write("m.ply", ply_with("1.000000 1.000000 1.000000", "1.0 one 1.0")),
                    "ply word in a number");

    const std::string off = test::text(test::cube_off());
    auto off_with = [&](const std::string& from, const std::string& to) {
        std::string s = off;
        s.replace(s.find(from), from.size(), to);
        return test::bytes_of(s);
    };
    expect_io_error(write("m.off", off_with("8 6 12", "80 6 12")), "off declares 80 vertices");
    expect_io_error(write("m.off", off_with("8 6 12", "8 60 12")), "off declares 60 faces");
    expect_io_error(write("m.off", off_with("8 6 12", "eight 6 12")), "off word for a count");

    const std::string gltf = test::text(test::cube_gltf());
    auto gltf_with = [&](const std::string& from, const std::string& to) {
        std::string s = gltf;
        s.replace(s.find(from), from.size(), to);
        return test::bytes_of(s);
    };
    expect_io_error(write("m.gltf", gltf_with("\"count\":36", "\"count\":3600")),
                    "gltf accessor past its buffer view");
    expect_io_error(write("m.gltf", gltf_with("\"byteLength\":144", "\"byteLength\":1440")),
                    "gltf buffer view past its buffer");
    expect_io_error(write("m.gltf", gltf_with("\"version\":\"2.0\"", "\"version\":\"7.0\"")),
                    "gltf unknown version");
    expect_io_error(write("m.gltf", gltf_with("\"mesh\":0}", "\"mesh\":5}")),
                    "gltf node names a missing mesh");

    // A chunk length beyond the file once made assimp allocate that much (minutes for 4 GiB).
    for (const std::uint32_t length : {0xffffffffu, 1u << 30, 4096u}) {
        Bytes glb = test::cube_glb();
        std::memcpy(glb.data() + 12, &length, 4); // JSON chunk length
        expect_io_error(write("m.glb", glb), "glb JSON chunk of " + std::to_string(length));
        glb = test::cube_glb();
        const std::size_t bin_header = glb.size() - test::gltf_buffer().size() - 8;
        std::memcpy(glb.data() + bin_header, &length, 4); // BIN chunk length
        expect_io_error(write("m.glb", glb), "glb BIN chunk of " + std::to_string(length));
        glb = test::cube_glb();
        std::memcpy(glb.data() + 8, &length, 4); // total length
        expect_io_error(write("m.glb", glb), "glb total length " + std::to_string(length));
    }
}

/// A NaN or Inf coordinate in a file is data, not a parse error: the loader keeps it and the
/// Scene skips and counts the triangles that use it (docs/robustness.md). Vertex 7 of the
/// cube is corner of 5 of its 12 fan-split triangles.
TEST_F(MeshIo, NonFiniteCoordinatesLoadAndTheSceneSkipsTheirTriangles) {
    auto with_text = [](Bytes bytes, const std::string& from, const std::string& to) {
        std::string s = test::text(bytes);
        const auto at = s.rfind(from);
        EXPECT_NE(at, std::string::npos) << from;
        return test::bytes_of(s.replace(at, from.size(), to));
    };
    const std::string last_vertex = "0.000000 1.000000 1.000000";
    std::vector<std::pair<std::string, Bytes>> files;
    for (const std::string bad : {"nan", "inf", "-inf"}) {
        const std::string vertex = "0.000000 " + bad + " 1.000000";
        files.emplace_back("bad.ply", with_text(test::cube_ply_ascii(), last_vertex, vertex));
        files.emplace_back("bad.off", with_text(test::cube_off(), last_vertex, vertex));
        files.emplace_back("bad.obj",
                           with_text(test::cube_obj(), "v " + last_vertex, "v " + vertex));
    }
    for (const float bad :
         {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
        Bytes ply = test::cube_ply_binary();
        const std::size_t faces = 6 * (1 + 4 * 4);
        std::memcpy(ply.data() + ply.size() - faces - 8, &bad, 4); // vertex 7, y
        files.emplace_back("bad_bin.ply", ply);
        Bytes glb = test::cube_glb();
        const std::size_t bin = glb.size() - test::gltf_buffer().size();
        std::memcpy(glb.data() + bin + 7 * 12 + 4, &bad, 4); // vertex 7, y
        files.emplace_back("bad.glb", glb);
    }
    for (const auto& [name, bytes] : files) {
        const Mesh mesh = load_mesh(write(name, bytes));
        const std::size_t instances = mesh.triangle_count() / 12;
        ASSERT_EQ(mesh.triangle_count(), 12 * instances) << name;
        const Scene scene(mesh.view());
        EXPECT_EQ(scene.report().triangles.non_finite, 5 * instances) << name;
        EXPECT_EQ(scene.report().triangles.kept, 7 * instances) << name;
        SceneOptions strict;
        strict.strict = true;
        try {
            const Scene rejected(mesh.view(), strict);
            ADD_FAILURE() << name << ": strict Scene built";
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::invalid_mesh) << name << ": " << e.what();
        }
    }
}

TEST_F(MeshIo, DescribeReportsCountsAndBounds) {
    const Mesh mesh = load_mesh(write("cube.off", test::cube_off()));
    const std::string text = describe(mesh);
    EXPECT_NE(text.find("cube"), std::string::npos) << text;
    EXPECT_NE(text.find("12 triangles"), std::string::npos) << text;
    EXPECT_NE(text.find("8 vertices"), std::string::npos) << text;
    EXPECT_NE(text.find("(0, 0, 0) - (1, 1, 1)"), std::string::npos) << text;
}

TEST_F(MeshIo, SharedSceneHonoursTheEnvironmentAndReportsAbsence) {
    const fs::path file = write("my_scene.ply.gz", test::gzip_bytes(test::cube_ply_binary()));
    const char* old = std::getenv("KDPACK_SCENES_DIR");
    const std::string saved = old ? old : "";
    ::setenv("KDPACK_SCENES_DIR", dir_.c_str(), 1);
    const auto found = shared_scene("my_scene.ply.gz");
    const auto absent = shared_scene("no_such_scene.ply.gz");
    if (old)
        ::setenv("KDPACK_SCENES_DIR", saved.c_str(), 1);
    else
        ::unsetenv("KDPACK_SCENES_DIR");
    ASSERT_TRUE(found.has_value());
    EXPECT_TRUE(fs::equivalent(*found, file));
    EXPECT_FALSE(absent.has_value());
}

} // namespace
} // namespace kdpack::tools
