// Reading a mesh file's bytes with bounded memory (internal to kdpack::tools).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace kdpack::tools::detail {

/// Bytes of content after which the format's header must have ended (a PLY header, the OFF
/// counts, the GLB length); real headers are a few hundred bytes.
inline constexpr std::size_t kHeadBytes = std::size_t{1} << 20;

/// What a format's header allows: given the first kHeadBytes of the content, the most bytes
/// the whole content may have (numeric_limits::max() when the format declares no sizes);
/// throws kdpack::Error(io) when those bytes cannot start the format.
using HeaderBound = std::function<std::size_t(std::span<const unsigned char> head)>;

/// a + b and a * b, saturated at the largest size_t: content bounds from hostile counts.
inline std::size_t saturating_add(std::size_t a, std::size_t b) {
    return a > std::numeric_limits<std::size_t>::max() - b ? std::numeric_limits<std::size_t>::max()
                                                           : a + b;
}
inline std::size_t saturating_mul(std::size_t a, std::size_t b) {
    return b != 0 && a > std::numeric_limits<std::size_t>::max() / b
               ? std::numeric_limits<std::size_t>::max()
               : a * b;
}

/// The content of the file at `path`: its bytes, or when `gzipped` their decompression.
/// Content larger than `max_bytes` is kdpack::Error(out_of_memory); a gzip stream is inflated
/// only up to kHeadBytes before `bound` is asked, and content beyond that bound is
/// Error(io), so neither is ever held in memory. Other failures are Error(io).
std::vector<unsigned char> read_content(const std::filesystem::path& path, bool gzipped,
                                        std::size_t max_bytes, const HeaderBound& bound,
                                        const std::string& what);

} // namespace kdpack::tools::detail
