find_package(benchmark CONFIG REQUIRED)

# Kernel throughput, every SIMD kernel against its scalar reference (docs/vectorization.md).
add_executable(kdpack-bench-kernels bench_kernels.cpp)
target_link_libraries(kdpack-bench-kernels PRIVATE kdpack::kernels benchmark::benchmark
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
if(TARGET kdpack_support)
  add_executable(kdpack-build-stats kd_build_stats.cpp)
  target_link_libraries(kdpack-build-stats PRIVATE kdpack::kdpack kdpack::support kdpack_warnings)
endif()
