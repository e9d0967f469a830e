#include "kdpack_tools/mesh_io.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <span>

#include "assimp_import.hpp"
#include "gzip.hpp"
#include "kdpack/error.hpp"
#include "off_reader.hpp"
#include "ply_reader.hpp"

namespace kdpack::tools {

Box3 Mesh::bounds() const {
    Box3 box;
    // Box3::extend uses std::min/max with the box first, so NaN coordinates are skipped.
    for (std::size_t i = 0; i + 2 < positions.size(); i += 3)
        box.extend(Point3{positions[i], positions[i + 1], positions[i + 2]});
    return box;
}

namespace {

enum class Format { obj, ply, off, gltf, glb };

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

Format format_of(const std::string& ext, const std::string& what) {
    if (ext == ".obj") return Format::obj;
    if (ext == ".ply") return Format::ply;
    if (ext == ".off") return Format::off;
    if (ext == ".gltf") return Format::gltf;
    if (ext == ".glb") return Format::glb;
    throw Error(ErrorCode::io, what + ": unsupported extension '" + ext +
                                   "' (expected .obj, .ply, .off, .gltf or .glb, optionally .gz)");
}

const char* hint_of(Format f) {
    constexpr std::array<const char*, 5> hints{"obj", "ply", "off", "gltf", "glb"};
    return hints[static_cast<int>(f)];
}

std::vector<unsigned char> read_file(const std::filesystem::path& path, const std::string& what) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(status)) throw Error(ErrorCode::io, what + ": file not found");
    if (std::filesystem::is_directory(status))
        throw Error(ErrorCode::io, what + ": is a directory, not a mesh file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(ErrorCode::io, what + ": cannot open for reading");
    std::vector<unsigned char> bytes{std::istreambuf_iterator<char>(in),
                                     std::istreambuf_iterator<char>()};
    if (in.bad()) throw Error(ErrorCode::io, what + ": read error");
    return bytes;
}

/// Bytes other than tab, newline, vertical tab, form feed and carriage return below 0x20 do
/// not occur in text files; one of them means binary garbage.
bool looks_like_text(std::span<const unsigned char> data) {
    return std::none_of(data.begin(), data.end(), [](unsigned char c) {
        return c < 0x20 && c != '\t' && c != '\n' && c != '\v' && c != '\f' && c != '\r';
    });
}

bool starts_with(std::span<const unsigned char> data, std::string_view prefix) {
    return data.size() >= prefix.size() && std::equal(prefix.begin(), prefix.end(), data.begin());
}

std::uint32_t read_u32_le(std::span<const unsigned char> data, std::size_t at) {
    return std::uint32_t{data[at]} | std::uint32_t{data[at + 1]} << 8 |
           std::uint32_t{data[at + 2]} << 16 | std::uint32_t{data[at + 3]} << 24;
}

/// Checks the GLB 2.0 container: header, then chunks whose lengths fit in the file, the first
/// being JSON. assimp trusts the chunk lengths and allocates what they say (a corrupt length
/// of 4 GiB made it allocate 4 GiB and spend minutes), so this runs before assimp.
void check_glb_container(std::span<const unsigned char> data, const std::string& what) {
    if (!starts_with(data, "glTF"))
        throw Error(ErrorCode::io, what + ": not a GLB file (no 'glTF' magic)");
    if (data.size() < 20) throw Error(ErrorCode::io, what + ": GLB header is cut off");
    if (read_u32_le(data, 4) != 2)
        throw Error(ErrorCode::io, what + ": unsupported GLB version (only glTF 2.0 binary)");
    const std::size_t length = read_u32_le(data, 8);
    if (length > data.size())
        throw Error(ErrorCode::io, what + ": GLB header declares " + std::to_string(length) +
                                       " bytes but the file has " + std::to_string(data.size()));
    if (!starts_with(data.subspan(16), "JSON"))
        throw Error(ErrorCode::io, what + ": the first GLB chunk is not JSON");
    for (std::size_t at = 12; at < length;) {
        if (length - at < 8) throw Error(ErrorCode::io, what + ": GLB chunk header is cut off");
        const std::size_t chunk = read_u32_le(data, at);
        if (chunk > length - at - 8)
            throw Error(ErrorCode::io, what + ": GLB chunk of " + std::to_string(chunk) +
                                           " bytes runs past the end of the file");
        at += 8 + chunk;
    }
}

/// Rejects content that cannot be the named format before assimp sees it. This turns binary
/// garbage into a precise message and keeps assimp from guessing another format from the
/// bytes (it tries every importer when the hinted one refuses).
void check_signature(Format format, std::span<const unsigned char> data, const std::string& what) {
    switch (format) {
    case Format::ply: // our own PLY and OFF readers check their headers themselves
    case Format::off:
        return;
    case Format::obj:
        if (!looks_like_text(data))
            throw Error(ErrorCode::io, what + ": OBJ file contains binary data");
        return;
    case Format::gltf: {
        std::size_t i = starts_with(data, "\xEF\xBB\xBF") ? 3 : 0; // UTF-8 byte order mark
        while (i < data.size() && std::isspace(data[i]))
            ++i;
        if (i == data.size() || data[i] != '{')
            throw Error(ErrorCode::io, what + ": not a glTF file (no JSON object)");
        return;
    }
    case Format::glb:
        check_glb_container(data, what);
        return;
    }
}

void check_indices(const Mesh& mesh, const std::string& what) {
    if (mesh.indices.empty()) throw Error(ErrorCode::io, what + ": no triangles in file");
    const std::size_t vertices = mesh.vertex_count();
    if (std::any_of(mesh.indices.begin(), mesh.indices.end(),
                    [vertices](std::uint32_t i) { return i >= vertices; }))
        throw Error(ErrorCode::io, what + ": vertex index out of range");
}

} // namespace

Mesh load_mesh(const std::filesystem::path& path) {
    const std::string what = path.string();
    std::string ext = lower(path.extension().string());
    std::filesystem::path inner = path;
    const bool gzipped = ext == ".gz";
    if (gzipped) {
        inner = path.stem();
        ext = lower(inner.extension().string());
    }
    const Format format = format_of(ext, what);

    std::vector<unsigned char> bytes = read_file(path, what);
    if (bytes.empty()) throw Error(ErrorCode::io, what + ": empty file");
    if (gzipped) {
        bytes = detail::gunzip(bytes, what);
        if (bytes.empty()) throw Error(ErrorCode::io, what + ": empty after decompression");
    }
    check_signature(format, bytes, what);

    Mesh mesh = format == Format::ply   ? detail::read_ply(bytes, what)
                : format == Format::off ? detail::read_off(bytes, what)
                : gzipped               ? detail::assimp_import_memory(bytes, hint_of(format), what)
                                        : detail::assimp_import_file(path, what);
    mesh.name = inner.stem().string();
    check_indices(mesh, what);
    return mesh;
}

std::string describe(const Mesh& mesh) {
    const Box3 b = mesh.bounds();
    char text[256];
    std::snprintf(text, sizeof text,
                  "%s: %zu triangles, %zu vertices, bounds (%g, %g, %g) - (%g, %g, %g)",
                  mesh.name.c_str(), mesh.triangle_count(), mesh.vertex_count(), b.lo.x, b.lo.y,
                  b.lo.z, b.hi.x, b.hi.y, b.hi.z);
    return text;
}

std::optional<std::filesystem::path> shared_scene(std::string_view file_name) {
    std::vector<std::filesystem::path> folders;
    if (const char* env = std::getenv("KDPACK_SCENES_DIR"); env != nullptr && *env != '\0')
        folders.emplace_back(env);
    folders.push_back(std::filesystem::path(KDPACK_SOURCE_DIR) / ".." / "shared" / "scenes" /
                      "ply");
    for (const auto& folder : folders) {
        std::error_code ec;
        const auto candidate = folder / file_name;
        if (std::filesystem::is_regular_file(candidate, ec)) return candidate.lexically_normal();
    }
    return std::nullopt;
}

} // namespace kdpack::tools
