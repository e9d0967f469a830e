# Examples of embedding kdpack: the README's minimal program and the kdpack-render renderer.
# tools/ (the tools layer) is added by the top-level CMakeLists.txt: benchmarks and tests use
# it without the examples.

# minimal.cpp is also compiled and run by tests/examples, which checks what it prints.
add_executable(kdpack-minimal minimal.cpp)
target_link_libraries(kdpack-minimal PRIVATE kdpack::kdpack kdpack_warnings)

# kdpack-render: AO + point-light renderer, kdpack or Embree backend, debug views, PNG output.
if(KDPACK_WITH_TOOLS AND KDPACK_WITH_EMBREE AND TARGET kdpack_tools)
  find_package(cxxopts CONFIG REQUIRED)
  find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
  find_library(STB_LIBRARY stb REQUIRED) # libstb-dev: the library holds the implementations
  add_executable(kdpack-render
    render/main.cpp
    render/options.cpp
    render/render_loop.cpp
    render/shading.cpp
    render/kdpack_backend.cpp
    render/embree_backend.cpp
    render/debug_views.cpp
    render/image_diff.cpp
    render/png_output.cpp
    render/progress.cpp
  )
  target_include_directories(kdpack-render PRIVATE ${STB_INCLUDE_DIR})
  target_link_libraries(kdpack-render PRIVATE kdpack::kdpack kdpack::tools cxxopts::cxxopts
                        ${STB_LIBRARY} kdpack_warnings)
endif()
