// Progress on stderr, so that stdout carries only a program's results. One class for the two
// forms the programs use:
// - steps (kdpack-bench): step("what") prints the line "[   12.3 s] what", in seconds since the
//   Progress was made. The lines name what is being done, never a throughput.
// - a bar over a known number of work items (kdpack-render): advance() from any thread, as
//   each item is done. Quick jobs print nothing; after a second the bar is drawn by whichever
//   thread finishes an item, at most ten times a second, and erased by the destructor.
// A disabled Progress (--quiet, --no-progress) prints nothing.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace kdpack::tools {

class Progress {
  public:
    /// For steps. Prints nothing unless `enabled`.
    explicit Progress(bool enabled) : Progress({}, 0, enabled) {}
    /// For a bar named `label` ("kdpack", "embree") over `total` work items.
    Progress(std::string label, std::size_t total, bool enabled);
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;
    /// Erases the bar if one was drawn.
    ~Progress();

    /// One line "[seconds since construction] what".
    void step(const std::string& what) const;
    /// One more work item of the bar is done (thread-safe).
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

} // namespace kdpack::tools
