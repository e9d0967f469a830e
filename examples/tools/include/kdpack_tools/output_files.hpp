// The tools' output paths, checked before the work: a run of minutes must not end in "cannot
// write", and a bad path is a bad argument like any other (std::invalid_argument, exit 2).
#pragma once

#include <filesystem>
#include <string>

namespace kdpack::tools {

/// Throws std::invalid_argument naming `option` and the reason unless `file` can be written:
/// it is not a folder, and it opens for writing (an existing file, untouched) or can be
/// created in its folder (the probe is removed again).
void require_writable_file(const std::filesystem::path& file, const std::string& option);

/// Creates `folder` and its parents where missing, then checks as above that a new file can be
/// created in it.
void require_writable_folder(const std::filesystem::path& folder, const std::string& option);

} // namespace kdpack::tools
