// kdpack-bench-kernels: throughput of every SIMD ray kernel against its scalar reference
// (vectorization guard, layer 3; docs/vectorization.md).
//
// Every entry point of kdpack::KernelTable<W> (the kernel cases, benchmarks/cases/
// kernel_cases.hpp: inputs, rounds and the tests each round performs), for W = 4, 8, 16,
// runs twice on the same inputs: the scalar table (Isa::scalar, a loop over lanes) and the
// ISA of that width (sse4, avx2, avx512) when this CPU runs it. Benchmarks are named
// <kernel>/w<W>/<isa>; counter ray_hit_rate is the share of rays (lanes) the kernel reports.
//
// Validate before timing (../shared/STYLE.md, practice 11): each benchmark first runs its kernel
// and the scalar table over all its inputs and stops with SkipWithError unless every output bit
// agrees (the kernels are bit-identical to the references, docs/numerics.md).
//
// items_per_second counts ray-primitive tests as the scalar reference performs them
// (tests_per_round). An ISA's rate over the scalar rate of the same kernel and width is
// therefore its speedup; benchmarks/kernel_speedup.py prints that table from the JSON output.
// Instructions per test of the same rounds: kdpack-count-instructions (tests/vectorization).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>

#include "kdpack/isa.hpp"
#include "kdpack/kernels.hpp"
#include "kernel_cases.hpp"

namespace {

using namespace kdpack;
using cases::KernelCase;
using cases::KernelInputs;
using cases::KernelOutputs;

constexpr Isa isa_of_width(int w) {
    return w == 4 ? Isa::sse4 : w == 8 ? Isa::avx2 : Isa::avx512;
}

std::string benchmark_name(const char* kernel, int w, Isa isa) {
    return std::string(kernel) + "/w" + std::to_string(w) + "/" + std::string(isa_name(isa));
}

template <int W>
void run_benchmark(benchmark::State& state, const KernelCase<W>& c, const KernelInputs<W>& in,
                   Isa isa) {
    const KernelTable<W>& table = kernels<W>(isa);
    KernelOutputs<W> expected(in), got(in);
    c.round(kernels<W>(Isa::scalar), in, expected);
    c.round(table, in, got);
    if (!cases::same_outputs(expected, got)) {
        state.SkipWithError("outputs differ from the scalar reference");
        return;
    }
    for (auto _ : state) {
        c.round(table, in, got);
        benchmark::ClobberMemory();
    }
    const std::size_t tests = c.tests(in);
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * tests));
    state.counters["tests_per_round"] = static_cast<double>(tests);
    state.counters["ray_hit_rate"] = expected.hit_rate();
}

template <int W>
void register_width(const KernelInputs<W>& in) {
    for (const KernelCase<W>& c : cases::kernel_cases<W>())
        for (Isa isa : {Isa::scalar, isa_of_width(W)}) {
            if (!isa_supported(isa)) continue;
            benchmark::RegisterBenchmark(
                benchmark_name(c.name, W, isa).c_str(),
                [c, &in, isa](benchmark::State& state) { run_benchmark<W>(state, c, in, isa); });
        }
}

} // namespace

int main(int argc, char** argv) {
    try {
        static const cases::KernelScene scene = cases::make_kernel_scene();
        static const KernelInputs<4> in4(scene);
        static const KernelInputs<8> in8(scene);
        static const KernelInputs<16> in16(scene);
        for (Isa isa : {Isa::sse4, Isa::avx2, Isa::avx512})
            if (!isa_supported(isa))
                std::fprintf(stderr, "note: %s not supported here; its benchmarks are not run\n",
                             std::string(isa_name(isa)).c_str());
        register_width(in4);
        register_width(in8);
        register_width(in16);
        benchmark::AddCustomContext("kdpack.rays", std::to_string(cases::kKernelRays));
        benchmark::AddCustomContext("kdpack.triangles", std::to_string(cases::kKernelTriangles));
        benchmark::Initialize(&argc, argv);
        if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
        benchmark::RunSpecifiedBenchmarks();
        benchmark::Shutdown();
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "kdpack-bench-kernels: %s\n", e.what());
        return 1;
    }
}
