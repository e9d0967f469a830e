// load_mesh() under hostile sizes: gzip bombs, headers that lie about their counts, content
// over LoadOptions::max_bytes, and a machine with too little memory. Each load runs in a
// forked child, so that its peak resident set is measured on its own (and an address-space
// limit, where one is set, binds only the child).
#include <gtest/gtest.h>

#include <cctype>
#include <string>

#include "child_process.hpp"
#include "kdpack/error.hpp"
#include "kdpack_tools/mesh_io.hpp"
#include "test_files.hpp"

namespace kdpack::tools {
namespace {

namespace fs = std::filesystem;
using test::Bytes;

constexpr std::size_t kMiB = std::size_t{1} << 20;

/// "<code> <message>" of the Error a load throws, or what went wrong instead.
std::string load_error(const fs::path& path, const LoadOptions& options = {}) {
    try {
        const Mesh mesh = load_mesh(path, options);
        return "loaded " + describe(mesh);
    } catch (const Error& e) {
        const char* code = e.code() == ErrorCode::io              ? "io"
                           : e.code() == ErrorCode::out_of_memory ? "out_of_memory"
                                                                  : "other";
        return std::string(code) + " " + e.what();
    }
}

/// A gigabyte of zeros, gzip'd: about 1 MB (made once, in milliseconds).
const Bytes& zero_bomb() {
    static const Bytes bomb = test::gzip_repeated({}, Bytes(kMiB, 0), 1024);
    return bomb;
}

class MeshIoLimits : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = test::scratch_root() /
               ("kdpack_mesh_io_limits_" +
                std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path write(const std::string& name, const Bytes& bytes) const {
        const fs::path path = dir_ / name;
        test::write_bytes(path, bytes);
        return path;
    }

    /// Loads `path` in a child and expects an error of `code` ("io", "out_of_memory") whose
    /// message contains the path and `fragment`, with at most `budget` bytes of peak memory
    /// above what this process has resident now.
    static void expect_bounded_error(const fs::path& path, const std::string& code,
                                     const std::string& fragment, std::size_t budget,
                                     const LoadOptions& options = {}) {
        const std::size_t before_kib = test::status_kib("VmRSS");
        const test::ChildResult child =
            test::run_in_child([&] { return load_error(path, options); });
        ASSERT_TRUE(child.exited_cleanly) << path << ": " << child.output;
        EXPECT_TRUE(child.output.starts_with(code + " ")) << path << ": " << child.output;
        EXPECT_NE(child.output.find(fragment), std::string::npos) << path << ": " << child.output;
        EXPECT_NE(child.output.find(path.string()), std::string::npos) << child.output;
        EXPECT_LT(child.max_rss_kib, before_kib + budget / 1024)
            << path << ": peak " << child.max_rss_kib << " KiB, " << before_kib
            << " KiB before the load";
    }

    fs::path dir_;
};

TEST_F(MeshIoLimits, TheBombBuilderMakesAStreamThatLoads) {
    // Trailing bytes after a binary PLY's data are ignored, so the cube plus zeros loads: the
    // stream gzip_repeated builds is sound, CRC and length included.
    const Bytes gz = test::gzip_repeated(test::cube_ply_binary(), Bytes(1000, 0), 50);
    EXPECT_EQ(load_mesh(write("cube.ply.gz", gz)).triangle_count(), 12u);
}

/// A gigabyte of zeros is rejected by the first megabyte, whatever the format claims (it
/// used to be inflated whole first: 3.1 GB and 25 s before "not a PLY file").
TEST_F(MeshIoLimits, AGzipBombIsRejectedByItsFirstMegabyte) {
    for (const char* ext : {".ply", ".off", ".obj", ".gltf", ".glb"})
        expect_bounded_error(write(std::string("bomb") + ext + ".gz", zero_bomb()), "io", "",
                             32 * kMiB);
}

/// A sound header followed by a gigabyte of zeros: inflated only as far as the header allows.
TEST_F(MeshIoLimits, ABombBehindASoundHeaderStopsWhereTheHeaderEnds) {
    for (const auto& [name, header] :
         {std::pair{"bomb.ply.gz", test::ply_header("binary_little_endian")},
          std::pair{"bomb_ascii.ply.gz", test::ply_header("ascii")},
          std::pair{"bomb.off.gz", std::string("OFF\n8 6 12\n")}}) {
        Bytes gz = test::gzip_bytes(test::bytes_of(header));
        gz.insert(gz.end(), zero_bomb().begin(), zero_bomb().end()); // a second gzip member
        expect_bounded_error(write(name, gz), "io", "bytes its header allows", 32 * kMiB);
    }
}

/// OBJ declares no counts: a gigabyte of valid vertex lines stops at LoadOptions::max_bytes.
TEST_F(MeshIoLimits, ContentOverMaxBytesIsOutOfMemoryBeforeItIsRead) {
    Bytes lines;
    while (lines.size() < kMiB)
        for (const char c : std::string("v 0 0 0\n"))
            lines.push_back(static_cast<unsigned char>(c));
    LoadOptions options;
    options.max_bytes = 16 * kMiB;
    expect_bounded_error(write("bomb.obj.gz", test::gzip_repeated({}, lines, 1024)),
                         "out_of_memory", "16777216 bytes of LoadOptions::max_bytes", 64 * kMiB,
                         options);
    // An uncompressed file over the limit is refused by its size, before it is read.
    Bytes big = test::cube_obj();
    for (int i = 0; i < 17; ++i)
        big.insert(big.end(), lines.begin(), lines.end());
    expect_bounded_error(write("big.obj", big), "out_of_memory", "LoadOptions::max_bytes", 8 * kMiB,
                         options);
}

/// Counts that the data cannot hold at their smallest item size are errors before they size
/// an allocation. 10^7 vertices over 10^7 bytes once passed a check that counted one byte per
/// item and allocated 120 MB of positions; 10^9 over nothing is the plain lie.
TEST_F(MeshIoLimits, CountsTheDataCannotHoldAreErrorsBeforeAllocating) {
    auto ply = [](const char* format, std::size_t vertices) {
        std::string h = test::ply_header(format);
        h.replace(h.find("vertex 8"), 8, "vertex " + std::to_string(vertices));
        return test::bytes_of(h);
    };
    const Bytes ten_megabytes(10'000'000, 0);
    for (const char* format : {"binary_little_endian", "ascii"}) {
        Bytes tiny = ply(format, 1'000'000'000);
        tiny.resize(tiny.size() + 100, '0');
        expect_bounded_error(write("lie.ply", tiny), "io", "declares 1000000000 items", 8 * kMiB);
        Bytes padded = ply(format, 10'000'000);
        padded.insert(padded.end(), ten_megabytes.begin(), ten_megabytes.end());
        expect_bounded_error(write("lie.ply.gz", test::gzip_bytes(padded)), "io",
                             "declares 10000000 items", 24 * kMiB);
    }
    Bytes off = test::bytes_of("OFF\n10000000 1 0\n");
    off.resize(off.size() + ten_megabytes.size(), ' ');
    expect_bounded_error(write("lie.off", off), "io", "declared counts exceed", 24 * kMiB);
}

/// Under a memory limit the loader's allocation fails; the error names the file and the size.
TEST_F(MeshIoLimits, AnAllocationThatFailsNamesTheFileAndTheBytes) {
    if (test::kSanitizerReservesAddressSpace)
        GTEST_SKIP() << "the sanitizer's shadow memory leaves no room for an RLIMIT_AS";
    // A sound binary PLY of 4 million vertices (48 MB), three of them forming a triangle.
    std::string header = test::ply_header("binary_little_endian");
    header.replace(header.find("vertex 8"), 8, "vertex 4000000");
    header.replace(header.find("face 6"), 6, "face 1");
    Bytes ply = test::bytes_of(header);
    ply.resize(ply.size() + 4'000'000 * 12, 0);
    ply.push_back(3);
    for (const std::int32_t i : {0, 1, 2})
        test::append_raw(ply, i);
    for (const auto& [name, bytes] :
         {std::pair{"big.ply", ply}, std::pair{"big.ply.gz", test::gzip_bytes(ply)}}) {
        const fs::path path = write(name, bytes);
        const test::ChildResult child =
            test::run_in_child([&] { return load_error(path); }, 16 * kMiB);
        ASSERT_TRUE(child.exited_cleanly) << name << ": " << child.output;
        const std::string asked = "out of memory: cannot allocate ";
        const std::size_t at = child.output.find(asked);
        EXPECT_TRUE(child.output.starts_with("out_of_memory ") && at != std::string::npos &&
                    std::isdigit(static_cast<unsigned char>(child.output[at + asked.size()])) &&
                    child.output.find(" bytes", at) != std::string::npos)
            << name << ": " << child.output;
        EXPECT_NE(child.output.find(path.string()), std::string::npos) << child.output;
        // Without the limit the same file loads.
        EXPECT_EQ(load_mesh(path).triangle_count(), 1u) << name;
    }
}

} // namespace
} // namespace kdpack::tools
