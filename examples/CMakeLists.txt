# Examples of embedding kdpack: the README's minimal program and the kdpack-render renderer.
# tools/ (the tools layer) is added by the top-level CMakeLists.txt: benchmarks and tests use
# it without the examples.

# minimal.cpp is also compiled and run by tests/examples, which checks what it prints.
add_executable(kdpack-minimal minimal.cpp)
target_link_libraries(kdpack-minimal PRIVATE kdpack::kdpack kdpack_warnings)

# kdpack-render: path tracer (or AO) with a point light, kdpack or Embree backend, debug views,
# PNG output.
if(KDPACK_WITH_TOOLS AND KDPACK_WITH_EMBREE AND TARGET kdpack_tools)
  find_package(cxxopts CONFIG REQUIRED)
  add_executable(kdpack-render
    render/main.cpp
    render/options.cpp
    render/render_loop.cpp
    render/shading.cpp
    render/path_tracer.cpp
    render/lighting.cpp
    render/tone_map.cpp
    render/kdpack_backend.cpp
    render/embree_backend.cpp
    render/debug_views.cpp
    render/image.cpp
    render/image_diff.cpp
  )
  target_link_libraries(kdpack-render PRIVATE kdpack::kdpack kdpack::tools cxxopts::cxxopts
                        kdpack_warnings)
endif()
