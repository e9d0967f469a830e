#include "kdpack_tools/mesh_io.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <span>
#include <stdexcept>

#include "assimp_import.hpp"
#include "content.hpp"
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

/// The total length a GLB 2.0 header declares, after checking its magic and version.
std::size_t glb_declared_length(std::span<const unsigned char> data, const std::string& what) {
    if (!starts_with(data, "glTF"))
        throw Error(ErrorCode::io, what + ": not a GLB file (no 'glTF' magic)");
    if (data.size() < 20) throw Error(ErrorCode::io, what + ": GLB header is cut off");
    if (read_u32_le(data, 4) != 2)
        throw Error(ErrorCode::io, what + ": unsupported GLB version (only glTF 2.0 binary)");
    return read_u32_le(data, 8);
}

/// Checks the GLB 2.0 container: header, then chunks whose lengths fit in the file, the first
/// being JSON. assimp trusts the chunk lengths and allocates what they say (a corrupt length
/// of 4 GiB made it allocate 4 GiB and spend minutes), so this runs before assimp.
void check_glb_container(std::span<const unsigned char> data, const std::string& what) {
    const std::size_t length = glb_declared_length(data, what);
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

/// What the header at the start of a gzip'd file allows its content to be (content.hpp).
std::size_t header_bound(Format format, std::span<const unsigned char> head,
                         const std::string& what) {
    switch (format) {
    case Format::ply:
        return detail::ply_content_bound(head, what);
    case Format::off:
        return detail::off_content_bound(head, what);
    case Format::glb:
        return glb_declared_length(head, what);
    case Format::obj: // no sizes declared: only LoadOptions::max_bytes bounds them
    case Format::gltf:
        check_signature(format, head, what);
        break;
    }
    return std::numeric_limits<std::size_t>::max();
}

void check_indices(const Mesh& mesh, const std::string& what) {
    if (mesh.indices.empty()) throw Error(ErrorCode::io, what + ": no triangles in file");
    const std::size_t vertices = mesh.vertex_count();
    if (std::any_of(mesh.indices.begin(), mesh.indices.end(),
                    [vertices](std::uint32_t i) { return i >= vertices; }))
        throw Error(ErrorCode::io, what + ": vertex index out of range");
}

/// load_mesh() apart from naming the mesh; `content` is set to the content's size once known.
Mesh load(const std::filesystem::path& path, Format format, bool gzipped,
          const LoadOptions& options, const std::string& what, std::size_t& content) {
    const std::vector<unsigned char> bytes = detail::read_content(
        path, gzipped, options.max_bytes,
        [&](std::span<const unsigned char> head) { return header_bound(format, head, what); },
        what);
    content = bytes.size();
    if (bytes.empty())
        throw Error(ErrorCode::io,
                    what + (gzipped ? ": empty after decompression" : ": empty file"));
    check_signature(format, bytes, what);

    Mesh mesh = format == Format::ply   ? detail::read_ply(bytes, what)
                : format == Format::off ? detail::read_off(bytes, what)
                : gzipped               ? detail::assimp_import_memory(bytes, hint_of(format), what)
                                        : detail::assimp_import_file(path, what);
    check_indices(mesh, what);
    return mesh;
}

} // namespace

Mesh load_mesh(const std::filesystem::path& path, const LoadOptions& options) {
    const std::string what = path.string();
    std::string ext = lower(path.extension().string());
    std::filesystem::path inner = path;
    const bool gzipped = ext == ".gz";
    if (gzipped) {
        inner = path.stem();
        ext = lower(inner.extension().string());
    }
    const Format format = format_of(ext, what);
    // The allocations sized by the file name their bytes themselves (allocation.hpp); any
    // other that fails (a vector growing, assimp's own) still names the file, not just
    // std::bad_alloc.
    std::size_t content = 0;
    const auto out_of_memory = [&](const std::exception& e) {
        return Error(ErrorCode::out_of_memory, what + ": out of memory (" + e.what() +
                                                   ") while loading " + std::to_string(content) +
                                                   " bytes of content");
    };
    Mesh mesh;
    try {
        mesh = load(path, format, gzipped, options, what, content);
    } catch (const std::bad_alloc& e) {
        throw out_of_memory(e);
    } catch (const std::length_error& e) {
        throw out_of_memory(e);
    }
    mesh.name = inner.stem().string();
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
