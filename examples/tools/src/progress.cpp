#include "kdpack_tools/progress.hpp"

#include <cstdio>
#include <utility>

namespace kdpack::tools {

namespace {
constexpr auto kQuietTime = std::chrono::seconds(1);           // shorter jobs draw no bar
constexpr auto kRedrawPeriod = std::chrono::milliseconds(100); // at most 10 redraws/s
constexpr int kBarWidth = 40;
} // namespace

Progress::Progress(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled) {}

Progress::~Progress() {
    if (drawn_) std::fprintf(stderr, "\r%*s\r", kBarWidth + 40, "");
}

void Progress::step(const std::string& what) const {
    if (!enabled_) return;
    const double seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    std::fprintf(stderr, "[%7.1f s] %s\n", seconds, what.c_str());
}

void Progress::advance() {
    const std::size_t done = done_.fetch_add(1, std::memory_order_relaxed) + 1;
    if (!enabled_) return;
    const Clock::time_point now = Clock::now();
    if (now - start_ < kQuietTime) return;
    // Drawing is best effort: a thread that finds another one drawing just moves on.
    std::unique_lock lock(draw_mutex_, std::try_to_lock);
    if (!lock.owns_lock() || now - last_draw_ < kRedrawPeriod) return;
    last_draw_ = now;
    draw(done);
}

void Progress::draw(std::size_t done) {
    const double fraction = total_ == 0 ? 1.0 : static_cast<double>(done) / total_;
    const int filled = static_cast<int>(fraction * kBarWidth);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    std::fprintf(stderr, "\r%s [%-*.*s%*s] %3d%% %.1fs", label_.c_str(), filled, filled,
                 "========================================", kBarWidth - filled, "",
                 static_cast<int>(fraction * 100.0), elapsed);
    std::fflush(stderr);
    drawn_ = true;
}

} // namespace kdpack::tools
