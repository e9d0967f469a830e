#include "off_reader.hpp"

#include <limits>

#include "polygon.hpp"
#include "text_scan.hpp"

namespace kdpack::tools::detail {

Mesh read_off(std::span<const unsigned char> bytes, const std::string& what) {
    TextScanner scan(bytes, what);
    const std::string_view keyword = scan.token(true, "'OFF'");
    if (!keyword.ends_with("OFF")) scan.fail("not an OFF file (no 'OFF' keyword)");
    if (keyword.find_first_of("4n") != std::string_view::npos)
        scan.fail("OFF files of other dimensions than 3 (4OFF, nOFF) are not supported");
    if (scan.more_on_line(true) && scan.token(true, "counts") == "BINARY")
        scan.fail("binary OFF is not supported");
    // The counts may follow the keyword on its line; token() skips newlines either way.
    const auto vertices = scan.number<std::uint64_t>(true, "vertex count");
    const auto faces = scan.number<std::uint64_t>(true, "face count");
    if (scan.more_on_line(true)) scan.number<std::uint64_t>(true, "edge count");
    // Each vertex needs at least 6 characters ("0 0 0\n"), each face 2: bound the counts
    // before allocating for them.
    if (vertices > scan.remaining() / 6 + 1 || faces > scan.remaining() / 2 + 1 ||
        vertices > std::numeric_limits<std::uint32_t>::max())
        scan.fail("declared counts exceed the file's size");

    Mesh mesh;
    mesh.positions.resize(3 * vertices);
    for (std::uint64_t v = 0; v < vertices; ++v) {
        for (int axis = 0; axis < 3; ++axis)
            mesh.positions[3 * v + axis] = scan.number<float>(true, "vertex coordinate");
        scan.skip_line(); // colours, normals, texture coordinates
    }
    mesh.indices.reserve(3 * faces);
    std::vector<std::int64_t> corners;
    for (std::uint64_t f = 0; f < faces; ++f) {
        const auto n = scan.number<std::uint64_t>(true, "face corner count");
        if (n > scan.remaining()) scan.fail("face corner count exceeds the file's size");
        corners.resize(n);
        for (auto& c : corners)
            c = scan.number<std::int64_t>(true, "vertex index");
        append_fan<std::int64_t>(mesh.indices, corners, vertices, what);
        scan.skip_line(); // a face colour
    }
    return mesh;
}

} // namespace kdpack::tools::detail
