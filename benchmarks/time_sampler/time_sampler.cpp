// libkdpack-time-sampler.so: where a program's time goes, on machines without hardware
// counters (these VMs: `perf stat` is "not supported", valgrind counts instructions but not
// stalls). Preloaded into any program, it interrupts the thread that loaded it every
// KDPACK_SAMPLE_US microseconds of wall time (default 400) and records the instruction pointer
// it interrupted; at exit it writes "<offset in the main executable> <count>" lines, sorted, to
// KDPACK_SAMPLE_OUT (default time-samples.txt). benchmarks/time_profile.py maps them to
// functions and instructions (docs/performance-log.md has two stalls found this way).
//
//   export KDPACK_SAMPLE_OUT=gcc.txt LD_PRELOAD=build/benchmarks/libkdpack-time-sampler.so
//   build/benchmarks/kdpack-traversal-stats --reps 3 sponza-dabrovic
//
// Only the main thread is sampled (a POSIX timer with SIGEV_THREAD_ID), so time a program on
// one thread. A sample lands on the instruction after the one that waited: read a hot
// instruction as "the one before me was slow" (a load that missed or stalled, a division).
#include <link.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <ucontext.h>

namespace {

// Room for about 28 minutes at the default interval; later samples are dropped and counted.
constexpr std::size_t kCapacity = std::size_t{1} << 22;
std::uintptr_t g_samples[kCapacity];
std::atomic<std::size_t> g_count{0};
timer_t g_timer;

void on_sample(int, siginfo_t*, void* context) {
    const auto* uc = static_cast<const ucontext_t*>(context);
    const std::size_t i = g_count.fetch_add(1, std::memory_order_relaxed);
    if (i < kCapacity) g_samples[i] = static_cast<std::uintptr_t>(uc->uc_mcontext.gregs[REG_RIP]);
}

int find_main_executable(dl_phdr_info* info, std::size_t, void* base) {
    if (info->dlpi_name == nullptr || info->dlpi_name[0] != '\0') return 0;
    *static_cast<std::uintptr_t*>(base) = info->dlpi_addr;
    return 1;
}

void write_samples() {
    timer_delete(g_timer);
    std::signal(SIGPROF, SIG_IGN);
    std::uintptr_t base = 0;
    dl_iterate_phdr(find_main_executable, &base);
    const std::size_t taken = g_count.load();
    const std::size_t n = std::min(taken, kCapacity);
    std::sort(g_samples, g_samples + n);
    const char* path = std::getenv("KDPACK_SAMPLE_OUT");
    std::FILE* out = std::fopen(path != nullptr ? path : "time-samples.txt", "w");
    if (out == nullptr) {
        std::perror("kdpack time sampler: cannot write the samples");
        return;
    }
    for (std::size_t i = 0; i < n;) {
        std::size_t j = i;
        while (j < n && g_samples[j] == g_samples[i])
            ++j;
        // Addresses outside the executable (shared libraries) wrap around; the reader drops
        // what no symbol of the executable covers.
        std::fprintf(out, "%lx %zu\n", static_cast<unsigned long>(g_samples[i] - base), j - i);
        i = j;
    }
    if (taken > n) std::fprintf(stderr, "kdpack time sampler: %zu samples dropped\n", taken - n);
    std::fclose(out);
}

__attribute__((constructor)) void start_sampling() {
    struct sigaction action {};
    action.sa_sigaction = on_sample;
    action.sa_flags = SA_SIGINFO | SA_RESTART;
    sigaction(SIGPROF, &action, nullptr);

    const char* interval = std::getenv("KDPACK_SAMPLE_US");
    const long us = interval != nullptr ? std::max(10L, std::atol(interval)) : 400L;
    sigevent event{};
    event.sigev_notify = SIGEV_THREAD_ID;
    event.sigev_signo = SIGPROF;
    event._sigev_un._tid = static_cast<pid_t>(syscall(SYS_gettid));
    if (timer_create(CLOCK_MONOTONIC, &event, &g_timer) != 0) {
        std::perror("kdpack time sampler: timer_create");
        return;
    }
    const timespec period{us / 1000000, (us % 1000000) * 1000};
    const itimerspec every{period, period};
    timer_settime(g_timer, 0, &every, nullptr);
    std::atexit(write_samples);
}

} // namespace
