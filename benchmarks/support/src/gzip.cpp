#include "gzip.hpp"

#include <zlib.h>

#include <algorithm>

#include "kdpack/error.hpp"

namespace kdpack::tools::detail {

bool has_gzip_magic(std::span<const unsigned char> data) {
    return data.size() >= 2 && data[0] == 0x1f && data[1] == 0x8b;
}

namespace {

/// RAII guard so that every exit path releases zlib's state.
struct Inflater {
    z_stream stream{};
    explicit Inflater(const std::string& what) {
        // 15 + 16: a gzip wrapper is required (a bare zlib or raw deflate stream is rejected).
        if (inflateInit2(&stream, 15 + 16) != Z_OK)
            throw Error(ErrorCode::io, what + ": zlib initialisation failed");
    }
    ~Inflater() { inflateEnd(&stream); }
    Inflater(const Inflater&) = delete;
    Inflater& operator=(const Inflater&) = delete;
};

} // namespace

std::vector<unsigned char> gunzip(std::span<const unsigned char> data, const std::string& what) {
    if (!has_gzip_magic(data)) throw Error(ErrorCode::io, what + ": not a gzip file (bad magic)");

    std::vector<unsigned char> out;
    // The ISIZE trailer would give the exact size, but in a truncated or corrupt file it is
    // arbitrary bytes; start at 4x the input (typical for meshes) and double as needed.
    out.resize(std::max<std::size_t>(4 * data.size(), 1 << 16));
    std::size_t produced = 0;
    std::size_t consumed = 0;

    Inflater inflater(what);
    z_stream& zs = inflater.stream;
    for (;;) {
        if (produced == out.size()) out.resize(out.size() * 2);
        // zlib counts in uInt (32 bits): feed and drain in chunks below that limit.
        constexpr std::size_t kChunk = std::size_t{1} << 30;
        zs.next_in = const_cast<Bytef*>(data.data() + consumed);
        zs.avail_in = static_cast<uInt>(std::min(data.size() - consumed, kChunk));
        zs.next_out = out.data() + produced;
        zs.avail_out = static_cast<uInt>(std::min(out.size() - produced, kChunk));
        const uInt in_before = zs.avail_in;
        const uInt out_before = zs.avail_out;

        const int rc = inflate(&zs, Z_NO_FLUSH);
        consumed += in_before - zs.avail_in;
        produced += out_before - zs.avail_out;

        if (rc == Z_STREAM_END) {
            // gzip allows several members back to back; anything else after a member is junk
            // we ignore only if it is zero padding (as some tools write).
            const bool rest_is_padding =
                std::all_of(data.begin() + static_cast<std::ptrdiff_t>(consumed), data.end(),
                            [](unsigned char c) { return c == 0; });
            if (rest_is_padding) break;
            if (!has_gzip_magic(data.subspan(consumed)))
                throw Error(ErrorCode::io, what + ": trailing garbage after the gzip stream");
            inflateReset(&zs);
            continue;
        }
        if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT)
            throw Error(ErrorCode::io, what + ": corrupt gzip data (" +
                                           (zs.msg ? zs.msg : "invalid deflate stream") + ")");
        if (rc == Z_MEM_ERROR) throw Error(ErrorCode::io, what + ": out of memory while inflating");
        // Z_BUF_ERROR or Z_OK with no input left and room for output: the stream ended early.
        if (consumed == data.size() && zs.avail_out > 0)
            throw Error(ErrorCode::io, what + ": truncated gzip stream");
    }
    out.resize(produced);
    return out;
}

} // namespace kdpack::tools::detail
