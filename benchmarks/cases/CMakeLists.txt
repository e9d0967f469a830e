# kdpack::bench_cases: the kernel and traversal cases that the micro-benchmarks time
# (benchmarks/) and the instruction-count guard counts (tests/vectorization), header-only, so
# that both measure the same work. It needs only the library (no tools layer), because the
# guard is built by `make vectorization-check` without the tools.
add_library(kdpack_bench_cases INTERFACE)
add_library(kdpack::bench_cases ALIAS kdpack_bench_cases)
target_include_directories(kdpack_bench_cases INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kdpack_bench_cases INTERFACE kdpack::kdpack)
