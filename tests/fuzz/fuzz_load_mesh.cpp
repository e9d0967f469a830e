// libFuzzer target for kdpack::tools::load_mesh(): the input is written to a scratch file
// and loaded through the public entry point, so the extension dispatch, gzip, signature
// check, reader and index check all run as for a real file. Compiled once per format:
// KDPACK_FUZZ_FORMAT indexes kFormats; with KDPACK_FUZZ_GZIP the first byte picks the format
// and the rest is the gzip'd file. The contract (mesh_io.hpp): a file either loads as a
// consistent mesh or throws kdpack::Error(io). Anything else (a crash, another exception, a
// mesh with an out-of-range index) aborts; so does Error(out_of_memory), which needs content
// beyond LoadOptions::max_bytes (2 GiB) or a failed allocation, and an input of kilobytes
// reaches neither unless a count read from it sizes an allocation unchecked.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <unistd.h>

#include "kdpack/error.hpp"
#include "kdpack_tools/mesh_io.hpp"

#ifndef KDPACK_FUZZ_FORMAT
#error "KDPACK_FUZZ_FORMAT must name an entry of kFormats"
#endif

namespace {

constexpr std::array<const char*, 5> kFormats = {".ply", ".off", ".obj", ".gltf", ".glb"};

/// A per-process scratch folder in memory when there is one (many executions per second).
std::filesystem::path scratch_folder() {
    std::error_code ec;
    const std::filesystem::path root = std::filesystem::is_directory("/dev/shm", ec)
                                           ? std::filesystem::path("/dev/shm")
                                           : std::filesystem::temp_directory_path();
    std::filesystem::path dir = root / ("kdpack-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return dir;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::filesystem::path dir = scratch_folder();
#ifdef KDPACK_FUZZ_GZIP
    if (size == 0) return 0;
    const std::string extension = std::string(kFormats[data[0] % kFormats.size()]) + ".gz";
    ++data;
    --size;
#else
    const std::string extension = kFormats[KDPACK_FUZZ_FORMAT];
#endif
    const std::filesystem::path path = dir / ("input" + extension);
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    try {
        const kdpack::tools::Mesh mesh = kdpack::tools::load_mesh(path);
        const std::size_t vertices = mesh.vertex_count();
        bool ok =
            mesh.positions.size() % 3 == 0 && mesh.indices.size() % 3 == 0 && !mesh.indices.empty();
        for (std::uint32_t i : mesh.indices)
            ok = ok && i < vertices;
        if (!ok) {
            std::fprintf(stderr, "fuzz_load_mesh: inconsistent mesh: %s\n",
                         kdpack::tools::describe(mesh).c_str());
            std::abort();
        }
    } catch (const kdpack::Error& e) {
        if (e.code() != kdpack::ErrorCode::io) {
            std::fprintf(stderr, "fuzz_load_mesh: error code is not io: %s\n", e.what());
            std::abort();
        }
    }
    return 0;
}
