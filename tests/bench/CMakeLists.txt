# kdpack-bench's own pieces (agreement rules, JSON writer) and a smoke run of the
# whole driver with a JSON shape check. Only when the driver is built (benchmarks + Embree).
if(KDPACK_BUILD_BENCHMARKS AND KDPACK_WITH_EMBREE AND KDPACK_WITH_TOOLS)
  kdpack_add_test(bench_driver_test
                  SOURCES agreement_test.cpp allocation_counter_test.cpp mode_agreement_test.cpp
                          json_writer_test.cpp
                  LIBS kdpack_bench_driver LABELS "bench;fast")

  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME bench_smoke
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench_smoke.py
                   $<TARGET_FILE:kdpack-bench> ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke)
  set_tests_properties(bench_smoke PROPERTIES LABELS "bench" TIMEOUT 300 SKIP_RETURN_CODE 77
                       ENVIRONMENT "KDPACK_SCENES_DIR=${KDPACK_SCENES_DIR}")
  # Two meshes as the geometries of one scene (the render tests' pair, in the repository).
  add_test(NAME bench_two_geometries
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench_smoke.py
                   $<TARGET_FILE:kdpack-bench> ${CMAKE_CURRENT_BINARY_DIR}/bench_two_geometries
                   ${PROJECT_SOURCE_DIR}/tests/examples/data/blocks.obj
                   ${PROJECT_SOURCE_DIR}/tests/examples/data/pyramid.obj)
  set_tests_properties(bench_two_geometries PROPERTIES LABELS "bench" TIMEOUT 300)

  # Output files that cannot be written and an empty --scene are errors (status 2) before the
  # scene is made; a file below a file cannot be created (ENOTDIR), whoever runs the test.
  set(bench $<TARGET_FILE:kdpack-bench>)
  set(unwritable ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
  kdpack_add_cli_test(bench_help EXIT 0 MATCH "Usage:.*--json" LABELS "bench;fast"
                      COMMAND ${bench} --help)
  foreach(option json png)
    kdpack_add_cli_test(bench_unwritable_${option} EXIT 2
                        MATCH "--${option}: cannot write .*Not a directory"
                        NO_MATCH "scene: (generating|loading)" LABELS "bench;fast"
                        COMMAND ${bench} --${option} ${unwritable}/out.${option})
  endforeach()
  kdpack_add_cli_test(bench_empty_scene EXIT 2 MATCH "--scene: empty path"
                      NO_MATCH "scene: (generating|loading)" LABELS "bench;fast"
                      COMMAND ${bench} --scene=)
  foreach(floor -1 1e31)
    kdpack_add_cli_test(bench_bad_floor_${floor} EXIT 2 MATCH "--floor must be a half-size"
                        NO_MATCH "scene: (generating|loading)" LABELS "bench;fast"
                        COMMAND ${bench} --floor=${floor})
  endforeach()
  kdpack_add_cli_test(bench_bad_floor_text EXIT 2 MATCH "abc.*failed to parse"
                      NO_MATCH "scene: (generating|loading)" LABELS "bench;fast"
                      COMMAND ${bench} --floor=abc)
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

# kdpack-build-stats --save / --load: a save and a load of one mesh print the load time next to
# the build's; a load of a file that is not there, or a save or load with two meshes, is
# status 2 with the reason.
if(TARGET kdpack-build-stats)
  set(build_stats $<TARGET_FILE:kdpack-build-stats>)
  set(blocks ${PROJECT_SOURCE_DIR}/tests/examples/data/blocks.obj)
  kdpack_add_cli_test(build_stats_save_load EXIT 0
                      MATCH "saved tree.kdt .*loaded tree.kdt: .* % of the build's wall time"
                      LABELS "bench;fast"
                      COMMAND ${build_stats} ${blocks} --watertight --save tree.kdt
                              --load tree.kdt)
  kdpack_add_cli_test(build_stats_load_missing EXIT 2 MATCH "cannot open saved tree 'absent.kdt'"
                      LABELS "bench;fast" COMMAND ${build_stats} ${blocks} --load absent.kdt)
  kdpack_add_cli_test(build_stats_save_two_meshes EXIT 2 MATCH "exactly one mesh"
                      ABSENT "tree.kdt" LABELS "bench;fast"
                      COMMAND ${build_stats} ${blocks} ${blocks} --save tree.kdt)
  # A value that is not a number is an error, not 0 (tools::parse_command_line).
  kdpack_add_cli_test(build_stats_word_kt EXIT 2
                      MATCH "kdpack-build-stats: .*abc.*failed to parse" LABELS "bench;fast"
                      COMMAND ${build_stats} --kt abc ${blocks})
endif()
if(TARGET kdpack-traversal-stats)
  kdpack_add_cli_test(traversal_stats_word_reps EXIT 2
                      MATCH "kdpack-traversal-stats: .*abc.*failed to parse" LABELS "bench;fast"
                      COMMAND $<TARGET_FILE:kdpack-traversal-stats> --reps abc default)
endif()
# The time sampler preloaded into a traversal run: its samples must land in kdpack's
# functions, as benchmarks/time_profile.py reads them.
if(TARGET kdpack-time-sampler AND TARGET kdpack-traversal-stats)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME time_sampler_profile
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/time_sampler_test.sh
                   $<TARGET_FILE:kdpack-time-sampler> $<TARGET_FILE:kdpack-traversal-stats>
                   ${PROJECT_SOURCE_DIR}/benchmarks/time_profile.py ${Python3_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR}/tests/examples/data/blocks.obj
                   ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(time_sampler_profile PROPERTIES LABELS "bench;fast" TIMEOUT 120)
endif()
