// Runs a piece of a test in a forked child, so that its peak memory can be measured on its
// own, or capped with an address-space limit, without touching the test process.
#pragma once

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstddef>
#include <exception>
#include <fstream>
#include <optional>
#include <string>

namespace kdpack::tools::test {

/// AddressSanitizer and ThreadSanitizer reserve terabytes of shadow address space, so an
/// RLIMIT_AS that leaves a program a few megabytes more than it has cannot be set under them.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitizerReservesAddressSpace = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr bool kSanitizerReservesAddressSpace = true;
#else
inline constexpr bool kSanitizerReservesAddressSpace = false;
#endif
#else
inline constexpr bool kSanitizerReservesAddressSpace = false;
#endif

/// A field of /proc/self/status in KiB ("VmRSS", "VmSize"); 0 when absent.
inline std::size_t status_kib(const std::string& field) {
    std::ifstream status("/proc/self/status");
    std::string key;
    std::size_t value = 0;
    while (status >> key) {
        if (key == field + ":" && status >> value) return value;
        status.ignore(1 << 16, '\n');
    }
    return 0;
}

struct ChildResult {
    std::string output;          ///< what the child's function returned
    bool exited_cleanly = false; ///< exit status 0 (the function returned)
    std::size_t max_rss_kib = 0; ///< the child's peak resident set
};

/// Forks, runs `f` (returning a string, e.g. an error message) in the child, optionally under
/// an RLIMIT_AS of its current address space plus `headroom` bytes, and returns what it
/// returned with the child's peak resident set (which starts at this process's VmRSS).
template <class F>
ChildResult run_in_child(F&& f, std::optional<std::size_t> headroom = std::nullopt) {
    int fds[2];
    if (pipe(fds) != 0) return {};
    const pid_t pid = fork();
    if (pid == 0) {
        close(fds[0]);
        std::string out;
        try {
            if (headroom) {
                const rlim_t limit = status_kib("VmSize") * rlim_t{1024} + *headroom;
                const rlimit as{limit, limit};
                if (setrlimit(RLIMIT_AS, &as) != 0) out = "setrlimit failed";
            }
            if (out.empty()) out = f();
        } catch (const std::exception& e) {
            out = std::string("uncaught exception: ") + e.what();
        }
        for (std::size_t at = 0; at < out.size();) {
            const ssize_t n = write(fds[1], out.data() + at, out.size() - at);
            if (n <= 0) break;
            at += static_cast<std::size_t>(n);
        }
        _exit(0); // no atexit handlers, no gtest teardown in the child
    }
    close(fds[1]);
    ChildResult result;
    char buffer[4096];
    for (ssize_t n; (n = read(fds[0], buffer, sizeof buffer)) > 0;)
        result.output.append(buffer, static_cast<std::size_t>(n));
    close(fds[0]);
    int status = 0;
    rusage usage{};
    if (pid > 0 && wait4(pid, &status, 0, &usage) == pid) {
        result.exited_cleanly = WIFEXITED(status) && WEXITSTATUS(status) == 0;
        result.max_rss_kib = static_cast<std::size_t>(usage.ru_maxrss);
    }
    return result;
}

} // namespace kdpack::tools::test
