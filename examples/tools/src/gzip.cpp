#include "gzip.hpp"

#include <algorithm>
#include <new>
#include <utility>

#include "allocation.hpp"
#include "kdpack/error.hpp"

namespace kdpack::tools::detail {

bool has_gzip_magic(std::span<const unsigned char> data) {
    return data.size() >= 2 && data[0] == 0x1f && data[1] == 0x8b;
}

Gunzip::Gunzip(std::span<const unsigned char> data, std::string what)
    : data_(data), what_(std::move(what)) {
    if (!has_gzip_magic(data)) throw Error(ErrorCode::io, what_ + ": not a gzip file (bad magic)");
    if (const std::size_t n = data.size(); n >= 4)
        isize_hint_ = std::size_t{data[n - 4]} | std::size_t{data[n - 3]} << 8 |
                      std::size_t{data[n - 2]} << 16 | std::size_t{data[n - 1]} << 24;
    // 15 + 16: a gzip wrapper is required (a bare zlib or raw deflate stream is rejected).
    if (inflateInit2(&zs_, 15 + 16) != Z_OK)
        throw Error(ErrorCode::io, what_ + ": zlib initialisation failed");
}

Gunzip::~Gunzip() {
    inflateEnd(&zs_);
}

std::vector<unsigned char> Gunzip::take() {
    out_.resize(produced_);
    return std::move(out_);
}

void Gunzip::grow(std::size_t next, std::size_t limit) {
    // The ISIZE trailer (the last member's size mod 2^32) is the size of a sound single-member
    // file: reserving it at once avoids the copies of doubling (up to twice the content).
    // It is only a hint: capped by `limit`, and when reserving it fails (a corrupt one may ask
    // for gigabytes) doubling still follows the real output.
    const std::size_t doubled =
        std::min(limit, std::max<std::size_t>(2 * out_.capacity(), 1 << 16));
    const std::size_t hinted = std::min(limit, isize_hint_ + 1); // + 1: room to see the end
    if (hinted > doubled && hinted >= next) {
        try {
            out_.reserve(hinted);
            return;
        } catch (const std::bad_alloc&) {
        }
    }
    checked_size(out_, std::max(doubled, next), what_, true);
}

void Gunzip::inflate_to(std::size_t size) {
    // The output grows in steps within its reserved capacity, so that pages are touched (and
    // resident) only as real output arrives.
    constexpr std::size_t kStep = std::size_t{1} << 20;
    while (!finished_ && produced_ < size) {
        if (produced_ == out_.size()) {
            std::size_t next = std::min(size, produced_ + kStep);
            if (next > out_.capacity() && out_.capacity() > produced_)
                next = out_.capacity(); // the reserved room first: it may be all there is
            else if (next > out_.capacity())
                grow(next, size);
            out_.resize(next); // within the capacity: cannot allocate
        }
        // zlib counts in uInt (32 bits): feed in chunks below that limit.
        constexpr std::size_t kChunk = std::size_t{1} << 30;
        zs_.next_in = const_cast<Bytef*>(data_.data() + consumed_);
        zs_.avail_in = static_cast<uInt>(std::min(data_.size() - consumed_, kChunk));
        zs_.next_out = out_.data() + produced_;
        zs_.avail_out = static_cast<uInt>(out_.size() - produced_);
        const uInt in_before = zs_.avail_in;
        const uInt out_before = zs_.avail_out;

        const int rc = inflate(&zs_, Z_NO_FLUSH);
        consumed_ += in_before - zs_.avail_in;
        produced_ += out_before - zs_.avail_out;

        if (rc == Z_STREAM_END) {
            // gzip allows several members back to back; anything else after a member is junk
            // we ignore only if it is zero padding (as some tools write).
            const auto rest = data_.subspan(consumed_);
            if (std::all_of(rest.begin(), rest.end(), [](unsigned char c) { return c == 0; })) {
                finished_ = true;
                break;
            }
            if (!has_gzip_magic(rest))
                throw Error(ErrorCode::io, what_ + ": trailing garbage after the gzip stream");
            inflateReset(&zs_);
            continue;
        }
        if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT)
            throw Error(ErrorCode::io, what_ + ": corrupt gzip data (" +
                                           (zs_.msg ? zs_.msg : "invalid deflate stream") + ")");
        if (rc == Z_MEM_ERROR)
            throw Error(ErrorCode::out_of_memory, what_ + ": out of memory while inflating");
        // Z_BUF_ERROR or Z_OK with no input left and room for output: the stream ended early.
        if (consumed_ == data_.size() && zs_.avail_out > 0)
            throw Error(ErrorCode::io, what_ + ": truncated gzip stream");
    }
}

} // namespace kdpack::tools::detail
