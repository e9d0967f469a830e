// The one error type kdpack throws at its API boundary. Hot paths never throw; they define a
// result (a miss) for bad rays instead. See docs/robustness.md for the full table.
#pragma once

#include <stdexcept>
#include <string>

namespace kdpack {

enum class ErrorCode {
    invalid_argument, ///< a caller-supplied value is out of its documented domain
    invalid_mesh,     ///< indices out of range, index count not a multiple of 3, ...
    unsupported_isa,  ///< KDPACK_ISA or a forced ISA names one this CPU/OS cannot run
    out_of_memory,    ///< a build was predicted to exceed available memory; a mesh file's
                      ///< content exceeded LoadOptions::max_bytes or its allocation failed
    io,               ///< a file could not be opened, read, written or parsed
    invalid_file,     ///< a saved tree is truncated, corrupt (checksum), of another format
                      ///< or format version, or inconsistent (Scene::load)
    stale_file,       ///< a valid saved tree of another mesh or other build options
};

class Error : public std::runtime_error {
  public:
    Error(ErrorCode code, const std::string& message)
        : std::runtime_error("kdpack: " + message), code_(code) {}
    ErrorCode code() const noexcept { return code_; }

  private:
    ErrorCode code_;
};

} // namespace kdpack
