// In-memory gzip decompression for the mesh loaders (internal to kdpack::support).
#pragma once

#include <span>
#include <string>
#include <vector>

namespace kdpack::tools::detail {

/// Whether `data` starts with the gzip magic bytes 1f 8b.
bool has_gzip_magic(std::span<const unsigned char> data);

/// Decompresses a gzip stream (several concatenated members are allowed, as gzip writes them).
/// Throws kdpack::Error(ErrorCode::io), prefixed with `what`, on corrupt or truncated data.
std::vector<unsigned char> gunzip(std::span<const unsigned char> data, const std::string& what);

} // namespace kdpack::tools::detail
