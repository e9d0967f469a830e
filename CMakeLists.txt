cmake_minimum_required(VERSION 3.25)
project(kdpack VERSION 0.1.0 DESCRIPTION "SIMD ray packets over a flattened SAH kd-tree"
        LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(KDPACK_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(KDPACK_BUILD_BENCHMARKS "Build benchmarks and the kdpack-bench driver" ${PROJECT_IS_TOP_LEVEL})
option(KDPACK_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(KDPACK_WITH_EMBREE "Build the Embree comparison (tests, benchmarks, examples)" ON)
option(KDPACK_WITH_TOOLS "Build the tools layer (examples/tools: loaders, scenes, cameras; assimp, zlib)" ON)
option(KDPACK_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (clang only; make fuzz)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# Debian's xsimd 8.1 target links a target named `xtl` without finding it; find it first.
find_package(xtl CONFIG REQUIRED)
find_package(xsimd 8.1 CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)

# Warnings for our own code only; never exported to consumers.
add_library(kdpack_warnings INTERFACE)
target_compile_options(kdpack_warnings INTERFACE -Wall -Wextra -Wpedantic)

include(KdpackIsa)

add_subdirectory(kernels)
add_subdirectory(accel)

# The tools layer (examples/tools, kdpack::tools): scene loaders, procedural scenes, cameras,
# workloads and the Embree adapter. The example renderer is its first user; benchmarks, tests
# and fuzzers use it from there. The core library never links it.
if(KDPACK_WITH_TOOLS AND (KDPACK_BUILD_TESTS OR KDPACK_BUILD_BENCHMARKS OR KDPACK_BUILD_EXAMPLES
                          OR KDPACK_BUILD_FUZZERS)
   AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/examples/tools/CMakeLists.txt)
  add_subdirectory(examples/tools)
endif()

# The kernel and traversal cases shared by the benchmarks and the instruction-count guard.
if(KDPACK_BUILD_TESTS OR KDPACK_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks/cases)
endif()

# Programs before tests: the tests of a program's command line exist only if its target does
# (if(TARGET ...) is evaluated as tests/ is read).
if(KDPACK_BUILD_TESTS)
  enable_testing()
endif()
if(KDPACK_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(KDPACK_BUILD_EXAMPLES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()
if(KDPACK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(KDPACK_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

include(KdpackInstall)
