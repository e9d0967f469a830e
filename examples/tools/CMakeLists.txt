# kdpack::tools: scene loading, procedural scenes, cameras, ray workloads and the Embree
# adapter. Used by tests, benchmarks and examples; the core library never links it.
find_package(assimp CONFIG REQUIRED)
find_package(ZLIB REQUIRED)

add_library(kdpack_tools STATIC
  src/content.cpp
  src/gzip.cpp
  src/mesh_io.cpp
  src/output_files.cpp
  src/assimp_import.cpp
  src/off_reader.cpp
  src/ply_reader.cpp
  src/procedural.cpp
  src/camera.cpp
  src/workloads.cpp
)
add_library(kdpack::tools ALIAS kdpack_tools)
target_include_directories(kdpack_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(kdpack_tools PUBLIC kdpack::internal TBB::tbb PRIVATE assimp::assimp ZLIB::ZLIB
                      kdpack_warnings)
# shared_scene() falls back to <source>/../shared/scenes/ply when KDPACK_SCENES_DIR is unset.
set_source_files_properties(src/mesh_io.cpp PROPERTIES
  COMPILE_DEFINITIONS "KDPACK_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")

# The Embree 3 baseline adapter.
if(KDPACK_WITH_EMBREE)
  find_package(embree 3.13 CONFIG REQUIRED)
  target_sources(kdpack_tools PRIVATE src/embree_scene.cpp)
  target_link_libraries(kdpack_tools PUBLIC embree)
  target_compile_definitions(kdpack_tools PUBLIC KDPACK_HAS_EMBREE=1)
endif()

# kdpack-views: depth-shaded PNGs of the camera table's views, to check them by eye.
find_package(cxxopts CONFIG REQUIRED)
find_path(KDPACK_STB_INCLUDE_DIR stb/stb_image_write.h REQUIRED)
find_library(KDPACK_STB_LIBRARY stb REQUIRED) # libstb-dev: the library holds the implementations
add_executable(kdpack-views tools/kdpack_views.cpp)
target_include_directories(kdpack-views PRIVATE ${KDPACK_STB_INCLUDE_DIR})
target_link_libraries(kdpack-views PRIVATE kdpack_tools cxxopts::cxxopts ${KDPACK_STB_LIBRARY}
                      kdpack_warnings)
# cxxopts parses with std::regex, whose libstdc++ 12 code GCC 12 reports as maybe-uninitialized
# once built with -fsanitize=address (make sanitize): a false positive in the standard library.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_FLAGS MATCHES "-fsanitize=address")
  target_compile_options(kdpack-views PRIVATE -Wno-maybe-uninitialized)
endif()
