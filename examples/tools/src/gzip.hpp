// In-memory gzip decompression for the mesh loaders (internal to kdpack::tools).
#pragma once

#include <zlib.h>

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace kdpack::tools::detail {

/// Whether `data` starts with the gzip magic bytes 1f 8b.
bool has_gzip_magic(std::span<const unsigned char> data);

/// Decompresses a gzip stream (several concatenated members are allowed, as gzip writes them)
/// in steps, so that the caller can read the header at the start of the content and bound the
/// rest by what that header needs before inflating it: a megabyte of gzip inflates to a
/// gigabyte. Corrupt or truncated data throws kdpack::Error(io), prefixed with `what`.
class Gunzip {
  public:
    Gunzip(std::span<const unsigned char> data, std::string what);
    ~Gunzip();
    Gunzip(const Gunzip&) = delete;
    Gunzip& operator=(const Gunzip&) = delete;

    /// Inflates until the output holds `size` bytes or the stream ends; never beyond `size`.
    void inflate_to(std::size_t size);
    /// Whether the whole stream has been inflated (and its checksums verified).
    bool finished() const { return finished_; }
    std::span<const unsigned char> output() const { return {out_.data(), produced_}; }
    /// The output, moved out.
    std::vector<unsigned char> take();

  private:
    /// Makes the output's capacity at least `next`, and at most `limit`.
    void grow(std::size_t next, std::size_t limit);

    std::span<const unsigned char> data_;
    std::string what_;
    z_stream zs_{};
    std::vector<unsigned char> out_;
    std::size_t produced_ = 0;
    std::size_t consumed_ = 0;
    std::size_t isize_hint_ = 0;
    bool finished_ = false;
};

} // namespace kdpack::tools::detail
