#include "timing.hpp"

#include <algorithm>

namespace kdpack::bench {

double seconds_of(const std::function<void()>& body) {
    const auto start = std::chrono::steady_clock::now();
    body();
    const auto stop = std::chrono::steady_clock::now();
    return std::chrono::duration<double>(stop - start).count();
}

Summary summarize(std::vector<double> samples) {
    std::sort(samples.begin(), samples.end());
    const std::size_t n = samples.size();
    const double median = n % 2 == 1 ? samples[n / 2] : 0.5 * (samples[n / 2 - 1] + samples[n / 2]);
    return {median, samples.front(), samples.back()};
}

std::vector<double> time_repetitions(int reps, const std::function<void()>& body) {
    std::vector<double> seconds;
    seconds.reserve(static_cast<std::size_t>(reps));
    for (int r = 0; r < reps; ++r)
        seconds.push_back(seconds_of(body));
    return seconds;
}

std::vector<double> mrays_per_second(const std::vector<double>& seconds, std::size_t rays) {
    std::vector<double> rates;
    rates.reserve(seconds.size());
    for (double s : seconds)
        rates.push_back(s > 0.0 ? static_cast<double>(rays) / s * 1e-6 : 0.0);
    return rates;
}

} // namespace kdpack::bench
