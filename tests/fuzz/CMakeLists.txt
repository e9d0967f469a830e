# libFuzzer targets (KDPACK_BUILD_FUZZERS; clang only). The whole build is expected to be
# instrumented with -fsanitize=fuzzer-no-link,address,undefined (`make fuzz` configures it so);
# the targets themselves link the libFuzzer driver. docs/robustness.md explains the targets.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "KDPACK_BUILD_FUZZERS needs clang (libFuzzer); configure with "
                      "-DCMAKE_CXX_COMPILER=clang++-14")
endif()

function(kdpack_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS;DEFINITIONS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_LIBS} kdpack_warnings)
  target_compile_definitions(${name} PRIVATE ${F_DEFINITIONS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

kdpack_add_fuzzer(fuzz_scene_build SOURCES fuzz_scene_build.cpp LIBS kdpack::kdpack)
# The saved-tree reader; it uses the private headers to read from memory and trace the tree.
kdpack_add_fuzzer(fuzz_scene_load SOURCES fuzz_scene_load.cpp LIBS kdpack::internal)

# One executable per loader format; KDPACK_FUZZ_FORMAT indexes kFormats in the source.
if(TARGET kdpack::tools)
  set(format 0)
  foreach(name ply off obj gltf glb)
    kdpack_add_fuzzer(fuzz_${name} SOURCES fuzz_load_mesh.cpp LIBS kdpack::tools
                      DEFINITIONS KDPACK_FUZZ_FORMAT=${format})
    math(EXPR format "${format} + 1")
  endforeach()
  kdpack_add_fuzzer(fuzz_gz SOURCES fuzz_load_mesh.cpp LIBS kdpack::tools
                    DEFINITIONS KDPACK_FUZZ_FORMAT=0 KDPACK_FUZZ_GZIP=1)
endif()
