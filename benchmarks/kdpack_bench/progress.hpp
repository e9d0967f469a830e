// Progress lines on stderr (stdout carries only the result tables). They name what is being
// done, never a throughput: numbers are printed only after every workload has been validated.
#pragma once

#include <string>

namespace kdpack::bench {

class Progress {
  public:
    explicit Progress(bool quiet) : quiet_(quiet) {}
    /// One line "[seconds since start] what".
    void step(const std::string& what) const;

  private:
    bool quiet_;
};

} // namespace kdpack::bench
