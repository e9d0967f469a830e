#include "off_reader.hpp"

#include <algorithm>
#include <limits>

#include "allocation.hpp"
#include "content.hpp"
#include "polygon.hpp"
#include "text_scan.hpp"

namespace kdpack::tools::detail {

namespace {

struct OffCounts {
    std::uint64_t vertices = 0;
    std::uint64_t faces = 0;
};

/// The keyword and the counts line, which the reader and the content bound both need.
OffCounts read_counts(TextScanner& scan) {
    const std::string_view keyword = scan.token(true, "'OFF'");
    if (!keyword.ends_with("OFF")) scan.fail("not an OFF file (no 'OFF' keyword)");
    if (keyword.find_first_of("4n") != std::string_view::npos)
        scan.fail("OFF files of other dimensions than 3 (4OFF, nOFF) are not supported");
    if (scan.more_on_line(true) && scan.token(true, "counts") == "BINARY")
        scan.fail("binary OFF is not supported");
    // The counts may follow the keyword on its line; token() skips newlines either way.
    OffCounts counts;
    counts.vertices = scan.number<std::uint64_t>(true, "vertex count");
    counts.faces = scan.number<std::uint64_t>(true, "face count");
    if (scan.more_on_line(true)) scan.number<std::uint64_t>(true, "edge count");
    return counts;
}

// The longest lines the content bound allows: a vertex with a normal, a colour and texture
// coordinates is 12 values of at most 64 characters; a face line of 64 KiB holds thousands of
// corners. The shortest: "0 0 0\n" and "0\n", and a triangle "3 0 1 2\n".
constexpr std::size_t kMaxVertexLineBytes = 1024;
constexpr std::size_t kMaxFaceLineBytes = 65536;
constexpr std::size_t kMinVertexLineBytes = 6;
constexpr std::size_t kMinFaceLineBytes = 2;
constexpr std::size_t kMinTriangleLineBytes = 8;

} // namespace

Mesh read_off(std::span<const unsigned char> bytes, const std::string& what) {
    TextScanner scan(bytes, what);
    const auto [vertices, faces] = read_counts(scan);
    // Bound the counts by what the rest of the file can hold before allocating for them (the
    // last line may lack its newline: + 1).
    if (vertices > scan.remaining() / kMinVertexLineBytes + 1 ||
        faces > scan.remaining() / kMinFaceLineBytes + 1 ||
        vertices > std::numeric_limits<std::uint32_t>::max())
        scan.fail("declared counts exceed the file's size");

    Mesh mesh;
    checked_size(mesh.positions, 3 * vertices, what);
    for (std::uint64_t v = 0; v < vertices; ++v) {
        for (int axis = 0; axis < 3; ++axis)
            mesh.positions[3 * v + axis] = scan.number<float>(true, "vertex coordinate");
        scan.skip_line(); // colours, normals, texture coordinates
    }
    // Room for the triangles the rest can hold, not for every face the header claims.
    checked_size(mesh.indices,
                 3 * std::min<std::uint64_t>(faces, scan.remaining() / kMinTriangleLineBytes + 1),
                 what, true);
    std::vector<std::int64_t> corners;
    for (std::uint64_t f = 0; f < faces; ++f) {
        const auto n = scan.number<std::uint64_t>(true, "face corner count");
        if (n > scan.remaining() / 2) scan.fail("face corner count exceeds the file's size");
        checked_size(corners, n, what);
        for (auto& c : corners)
            c = scan.number<std::int64_t>(true, "vertex index");
        append_fan<std::int64_t>(mesh.indices, corners, vertices, what);
        scan.skip_line(); // a face colour
    }
    return mesh;
}

std::size_t off_content_bound(std::span<const unsigned char> head, const std::string& what) {
    TextScanner scan(head, what);
    const auto [vertices, faces] = read_counts(scan);
    const std::size_t counts_end = head.size() - scan.remaining();
    return saturating_add(counts_end, saturating_add(saturating_mul(vertices, kMaxVertexLineBytes),
                                                     saturating_mul(faces, kMaxFaceLineBytes)));
}

} // namespace kdpack::tools::detail
