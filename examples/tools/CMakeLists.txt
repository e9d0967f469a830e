# kdpack::tools: scene loading, procedural scenes, cameras, ray workloads, PNG output, the
# programs' command lines and the Embree adapter. Used by examples, benchmarks and tests; the
# core library never links it.
find_package(assimp CONFIG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(cxxopts CONFIG REQUIRED)
find_path(KDPACK_STB_INCLUDE_DIR stb/stb_image_write.h REQUIRED)
find_library(KDPACK_STB_LIBRARY stb REQUIRED) # libstb-dev: the library holds the implementations

add_library(kdpack_tools STATIC
  src/command_line.cpp
  src/content.cpp
  src/gzip.cpp
  src/mesh_io.cpp
  src/output_files.cpp
  src/pixel_order.cpp
  src/assimp_import.cpp
  src/off_reader.cpp
  src/ply_reader.cpp
  src/png.cpp
  src/procedural.cpp
  src/progress.cpp
  src/camera.cpp
  src/workloads.cpp
)
add_library(kdpack::tools ALIAS kdpack_tools)
target_include_directories(kdpack_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${KDPACK_STB_INCLUDE_DIR})
target_link_libraries(kdpack_tools PUBLIC kdpack::internal TBB::tbb cxxopts::cxxopts PRIVATE assimp::assimp ZLIB::ZLIB
                      ${KDPACK_STB_LIBRARY} kdpack_warnings)
# shared_scene() falls back to <source>/../shared/scenes/ply when KDPACK_SCENES_DIR is unset.
set_source_files_properties(src/mesh_io.cpp PROPERTIES
  COMPILE_DEFINITIONS "KDPACK_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
# cxxopts parses with std::regex, whose libstdc++ 12 code GCC 12 reports as maybe-uninitialized
# once built with -fsanitize=address: a false positive in the standard library.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_FLAGS MATCHES "-fsanitize=address")
  set_source_files_properties(src/command_line.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()

# The Embree 3 baseline adapter.
if(KDPACK_WITH_EMBREE)
  find_package(embree 3.13 CONFIG REQUIRED)
  target_sources(kdpack_tools PRIVATE src/embree_scene.cpp)
  target_link_libraries(kdpack_tools PUBLIC embree)
  target_compile_definitions(kdpack_tools PUBLIC KDPACK_HAS_EMBREE=1)
endif()
