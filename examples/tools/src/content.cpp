#include "content.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <system_error>

#include "allocation.hpp"
#include "gzip.hpp"
#include "kdpack/error.hpp"

namespace kdpack::tools::detail {

namespace {

[[noreturn]] void throw_too_large(const std::string& what, std::size_t max_bytes) {
    throw Error(ErrorCode::out_of_memory, what + ": content is larger than the " +
                                              std::to_string(max_bytes) +
                                              " bytes of LoadOptions::max_bytes");
}

std::size_t plus_one(std::size_t n) {
    return n == std::numeric_limits<std::size_t>::max() ? n : n + 1;
}

std::vector<unsigned char> read_file(const std::filesystem::path& path, std::size_t max_bytes,
                                     const std::string& what) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(status)) throw Error(ErrorCode::io, what + ": file not found");
    if (std::filesystem::is_directory(status))
        throw Error(ErrorCode::io, what + ": is a directory, not a mesh file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(ErrorCode::io, what + ": cannot open for reading");
    std::vector<unsigned char> bytes;
    // A regular file's size is known: an oversized one is refused before it is read, and the
    // rest is read into place without regrowing. Other files (pipes) grow as they are read.
    if (std::filesystem::is_regular_file(status)) {
        const std::uintmax_t size = std::filesystem::file_size(path, ec);
        if (!ec && size > max_bytes) throw_too_large(what, max_bytes);
        if (!ec) checked_size(bytes, static_cast<std::size_t>(size), what, true);
    }
    char chunk[1 << 16];
    while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
        const auto n = static_cast<std::size_t>(in.gcount());
        const std::size_t at = bytes.size();
        if (n > max_bytes - at) throw_too_large(what, max_bytes);
        checked_size(bytes, at + n, what);
        std::memcpy(bytes.data() + at, chunk, n);
    }
    if (in.bad()) throw Error(ErrorCode::io, what + ": read error");
    return bytes;
}

} // namespace

std::vector<unsigned char> read_content(const std::filesystem::path& path, bool gzipped,
                                        std::size_t max_bytes, const HeaderBound& bound,
                                        const std::string& what) {
    std::vector<unsigned char> bytes = read_file(path, max_bytes, what);
    if (!gzipped || bytes.empty()) return bytes;

    Gunzip gz(bytes, what);
    gz.inflate_to(std::min(kHeadBytes, plus_one(max_bytes)));
    if (gz.finished()) return gz.take();
    if (gz.output().size() > max_bytes) throw_too_large(what, max_bytes);
    // The head is complete and more follows: the header decides how much more may.
    const std::size_t allowed = bound(gz.output());
    gz.inflate_to(plus_one(std::min(allowed, max_bytes)));
    if (gz.finished()) return gz.take();
    if (allowed < max_bytes)
        throw Error(ErrorCode::io, what + ": decompresses to more than the " +
                                       std::to_string(allowed) +
                                       " bytes its header allows (a gzip bomb or a corrupt file)");
    throw_too_large(what, max_bytes);
}

} // namespace kdpack::tools::detail
