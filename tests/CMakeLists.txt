find_package(GTest CONFIG REQUIRED)

# Real meshes live outside the repository; tests that use them print a visible SKIP-style
# message and fall back to procedural scenes when the folder is absent.
set(KDPACK_SCENES_DIR "${PROJECT_SOURCE_DIR}/../shared/scenes/ply" CACHE PATH
    "Folder with the shared benchmark meshes (*.ply.gz)")

# kdpack_add_test(<name> SOURCES ... [LIBS ...] [LABELS ...] [TIMEOUT s])
# One executable is one ctest entry, so a test's run time is easy to see and to budget.
function(kdpack_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  # Tests see the private headers (kdpack::internal): they check the tree and the kernels.
  target_link_libraries(${name} PRIVATE ${T_LIBS} kdpack::internal GTest::gtest_main
                        kdpack_warnings)
  add_test(NAME ${name} COMMAND ${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
                       ENVIRONMENT "KDPACK_SCENES_DIR=${KDPACK_SCENES_DIR}")
endfunction()

# kdpack_add_cli_test(<name> EXIT <status> MATCH <regex> [NO_MATCH <regex>] [ABSENT <path>]
#                     [LABELS ...] COMMAND <tool> [<argument>...])
# One command line of a tool, run by cli_test.cmake in its own folder (relative paths land in
# ${CMAKE_CURRENT_BINARY_DIR}/<name>): exit status, output, and a path it must not create.
function(kdpack_add_cli_test name)
  cmake_parse_arguments(T "" "EXIT;MATCH;NO_MATCH;ABSENT" "LABELS;COMMAND" ${ARGN})
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DEXIT=${T_EXIT} "-DMATCH=${T_MATCH}" "-DNO_MATCH=${T_NO_MATCH}"
                   "-DABSENT=${T_ABSENT}" -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/${name}
                   -P ${PROJECT_SOURCE_DIR}/tests/cli_test.cmake -- ${T_COMMAND})
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT 60
                       ENVIRONMENT "KDPACK_SCENES_DIR=${KDPACK_SCENES_DIR}")
endfunction()

# tools/ tests the tools layer itself (label tools); other folders guard their few tests that
# use it.
set(areas kernels simd vectorization accel reliability package examples bench)
if(TARGET kdpack_tools)
  list(APPEND areas tools)
endif()
foreach(area ${areas})
  add_subdirectory(${area})
endforeach()
