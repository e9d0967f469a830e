# kdpack-bench's own pieces (agreement rules, ray order, JSON writer) and a smoke run of the
# whole driver with a JSON shape check. Only when the driver is built (benchmarks + Embree).
if(KDPACK_BUILD_BENCHMARKS AND KDPACK_WITH_EMBREE AND KDPACK_WITH_TOOLS)
  kdpack_add_test(bench_driver_test
                  SOURCES agreement_test.cpp json_writer_test.cpp pixel_order_test.cpp
                  LIBS kdpack_bench_driver LABELS "bench;fast")

  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME bench_smoke
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench_smoke.py
                   $<TARGET_FILE:kdpack-bench> ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke)
  set_tests_properties(bench_smoke PROPERTIES LABELS "bench" TIMEOUT 300 SKIP_RETURN_CODE 77
                       ENVIRONMENT "KDPACK_SCENES_DIR=${KDPACK_SCENES_DIR}")
endif()

# The kd-tree micro-benchmarks validate before they time; run the small ones once so that a
# disagreement (SkipWithError) fails here, not in a docs run.
if(KDPACK_BUILD_BENCHMARKS AND KDPACK_WITH_EMBREE AND KDPACK_WITH_TOOLS)
  add_test(NAME kdtree_benchmark_validation
           COMMAND kdpack-bench-kdtree --benchmark_min_time=0
                   "--benchmark_filter=BM_Build/terrain_(8192|32768)/|BM_Trace/")
  set_tests_properties(kdtree_benchmark_validation PROPERTIES LABELS "bench" TIMEOUT 300
                       FAIL_REGULAR_EXPRESSION "ERROR OCCURRED"
                       ENVIRONMENT "KDPACK_SCENES_DIR=${KDPACK_SCENES_DIR}")
endif()
