// Wall-clock timing of repeated runs: the median and the min-max spread of the repetitions
// (the median resists the outliers a shared machine makes). The caller runs the warm-up.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <vector>

namespace kdpack::bench {

/// Seconds elapsed while `body` runs (steady clock).
double seconds_of(const std::function<void()>& body);

/// Median and spread of a set of samples.
struct Summary {
    double median = 0.0;
    double min = 0.0;
    double max = 0.0;
};

/// Summary of `samples` (must not be empty); the median of an even count is the mean of the
/// two middle samples.
Summary summarize(std::vector<double> samples);

/// Runs `body` `reps` times; returns the seconds of each run.
std::vector<double> time_repetitions(int reps, const std::function<void()>& body);

/// Throughput in millions of rays per second of each sample (seconds -> Mrays/s).
std::vector<double> mrays_per_second(const std::vector<double>& seconds, std::size_t rays);

} // namespace kdpack::bench
