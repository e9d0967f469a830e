find_package(benchmark CONFIG REQUIRED)
find_package(cxxopts CONFIG REQUIRED)
# GCC 12 at -O3 reports cxxopts' integer parsing (a std::string assigned a one-character
# literal) as a -Wrestrict overlap in the files that declare integer options: a false positive
# in libstdc++ (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set_source_files_properties(kd_build_stats.cpp kdpack_bench/options.cpp PROPERTIES
                              COMPILE_OPTIONS -Wno-restrict)
endif()

# Kernel throughput, every SIMD kernel against its scalar reference (docs/vectorization.md).
add_executable(kdpack-bench-kernels bench_kernels.cpp)
target_link_libraries(kdpack-bench-kernels PRIVATE kdpack::bench_cases benchmark::benchmark
                      kdpack_warnings)
if(KDPACK_BUILD_TESTS)
  # Every kernel benchmark validates its kernel against the scalar reference before timing;
  # run each once so that a disagreement (SkipWithError) fails here, not in the docs run.
  add_test(NAME kernel_benchmark_validation
           COMMAND kdpack-bench-kernels --benchmark_min_time=0)
  set_tests_properties(kernel_benchmark_validation PROPERTIES LABELS "benchmark"
                       FAIL_REGULAR_EXPRESSION "ERROR OCCURRED" TIMEOUT 60)
endif()

# kd-tree build statistics, cost-constant comparisons and build scaling (docs/kdtree.md).
if(TARGET kdpack_tools)
  add_executable(kdpack-build-stats kd_build_stats.cpp)
  target_link_libraries(kdpack-build-stats PRIVATE kdpack::kdpack kdpack::tools cxxopts::cxxopts
                        kdpack_warnings)
  # Packet traversal counters and single-thread speeds per mode (docs/traversal.md).
  add_executable(kdpack-traversal-stats traversal_stats.cpp)
  target_link_libraries(kdpack-traversal-stats PRIVATE kdpack::bench_cases kdpack::tools
                        cxxopts::cxxopts kdpack_warnings)

  # libkdpack-time-sampler.so: where the time goes without hardware counters (an LD_PRELOAD
  # sampler of the interrupted instruction; benchmarks/time_profile.py reads its output).
  if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    add_library(kdpack-time-sampler SHARED time_sampler/time_sampler.cpp)
    target_link_libraries(kdpack-time-sampler PRIVATE kdpack_warnings)
  endif()

  # kdpack-views: grey PNGs of the camera table's views, to check the benchmark cameras by eye
  # (docs/scenes.md). Its command line is tested in tests/tools.
  add_executable(kdpack-views kdpack_views.cpp)
  target_link_libraries(kdpack-views PRIVATE kdpack::tools cxxopts::cxxopts kdpack_warnings)
  # cxxopts parses with std::regex, whose libstdc++ 12 code GCC 12 reports as
  # maybe-uninitialized once built with -fsanitize=address: a false positive in the standard
  # library.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_FLAGS MATCHES "-fsanitize=address")
    target_compile_options(kdpack-views PRIVATE -Wno-maybe-uninitialized)
  endif()
endif()

# kdpack-bench: kdpack against Embree 3 on the same rays (docs/benchmarks.md). The driver's
# pieces form a library so that tests/bench can test them.
if(KDPACK_WITH_EMBREE AND TARGET kdpack_tools)
  find_package(embree 3.13 CONFIG REQUIRED)
  add_library(kdpack_bench_driver STATIC
    kdpack_bench/agreement.cpp
    kdpack_bench/allocation_counter.cpp
    kdpack_bench/embree_build.cpp
    kdpack_bench/embree_modes.cpp
    kdpack_bench/json_writer.cpp
    kdpack_bench/kdpack_build.cpp
    kdpack_bench/kdpack_modes.cpp
    kdpack_bench/machine_info.cpp
    kdpack_bench/options.cpp
    kdpack_bench/preview_png.cpp
    kdpack_bench/report.cpp
    kdpack_bench/scene_setup.cpp
    kdpack_bench/timing.cpp
    kdpack_bench/trace_mode.cpp
    kdpack_bench/workload_bench.cpp
    kdpack_bench/workloads.cpp
  )
  target_include_directories(kdpack_bench_driver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/kdpack_bench)
  target_link_libraries(kdpack_bench_driver PUBLIC kdpack::kdpack kdpack::tools embree
                        cxxopts::cxxopts PRIVATE kdpack_warnings)
  add_executable(kdpack-bench kdpack_bench/main.cpp)
  target_link_libraries(kdpack-bench PRIVATE kdpack_bench_driver kdpack_warnings)
  # kd-tree build per scene size and traversal per ray class, validated before timing.
  add_executable(kdpack-bench-kdtree bench_kdtree.cpp)
  target_link_libraries(kdpack-bench-kdtree PRIVATE kdpack_bench_driver benchmark::benchmark
                        kdpack_warnings)
endif()
