#include "kdpack_tools/output_files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace kdpack::tools {

namespace {

[[noreturn]] void fail(const std::string& option, const std::filesystem::path& path,
                       const std::string& reason) {
    throw std::invalid_argument(option + ": cannot write '" + path.string() + "': " + reason);
}

} // namespace

void require_writable_file(const std::filesystem::path& file, const std::string& option) {
    if (file.empty()) throw std::invalid_argument(option + ": empty path");
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec)) fail(option, file, "it is a folder");
    // Opening is the only test that knows every reason (permissions, read-only file systems,
    // a file where a folder should be); O_EXCL tells whether the probe made the file.
    bool created = true;
    int fd = open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0 && errno == EEXIST) {
        created = false;
        fd = open(file.c_str(), O_WRONLY | O_CLOEXEC);
    }
    if (fd < 0) fail(option, file, std::strerror(errno));
    close(fd);
    if (created) std::filesystem::remove(file, ec);
}

void require_writable_folder(const std::filesystem::path& folder, const std::string& option) {
    if (folder.empty()) throw std::invalid_argument(option + ": empty path");
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (ec) fail(option, folder, ec.message());
    if (!std::filesystem::is_directory(folder, ec)) fail(option, folder, "it is not a folder");
    std::string probe = (folder / ".kdpack-write-probe-XXXXXX").string();
    const int fd = mkstemp(probe.data());
    if (fd < 0) fail(option, folder, std::strerror(errno));
    close(fd);
    std::filesystem::remove(probe, ec);
}

} // namespace kdpack::tools
