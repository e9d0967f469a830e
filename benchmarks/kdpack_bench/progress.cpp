#include "progress.hpp"

#include <chrono>
#include <cstdio>

namespace kdpack::bench {

namespace {

double seconds_since_start() {
    static const auto start = std::chrono::steady_clock::now();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

} // namespace

void Progress::step(const std::string& what) const {
    const double now = seconds_since_start();
    if (quiet_) return;
    std::fprintf(stderr, "[%7.1f s] %s\n", now, what.c_str());
}

} // namespace kdpack::bench
