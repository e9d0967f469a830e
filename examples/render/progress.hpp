// A progress bar on stderr for renders that take more than a second; quick renders print
// nothing. Tiles report completion from any thread; whichever thread finishes a tile redraws
// the bar at most ten times a second.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace kdpack::render {

class Progress {
  public:
    /// `label` names the pass ("kdpack", "embree"); `total` is the number of work items.
    Progress(std::string label, std::size_t total, bool enabled);
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;
    /// Erases the bar if one was drawn.
    ~Progress();

    /// One more work item is done (thread-safe).
    void advance();

  private:
    using Clock = std::chrono::steady_clock;
    void draw(std::size_t done);

    std::string label_;
    std::size_t total_;
    bool enabled_;
    Clock::time_point start_ = Clock::now();
    std::atomic<std::size_t> done_{0};
    std::mutex draw_mutex_;
    Clock::time_point last_draw_{};
    bool drawn_ = false;
};

} // namespace kdpack::render
