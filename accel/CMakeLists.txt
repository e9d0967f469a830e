# kdpack::accel: the SAH kd-tree (build, flattened layout, traversal) and the Scene facade.
add_library(kdpack_accel STATIC
  src/kd_build_events.cpp
  src/kd_clip.cpp
  src/kd_flatten.cpp
  src/kd_memory.cpp
  src/kd_traverse.cpp
  src/kd_tree.cpp
  src/scene.cpp
  src/stream.cpp
  src/isa/scene_sse4.cpp
  src/isa/scene_avx2.cpp
  src/isa/scene_avx512.cpp
)
# Packet traversal: one TU per ISA with that ISA's flags.
foreach(isa sse4 avx2 avx512)
  kdpack_isa_sources(${isa} src/isa/scene_${isa}.cpp)
endforeach()
add_library(kdpack::accel ALIAS kdpack_accel)
set_target_properties(kdpack_accel PROPERTIES EXPORT_NAME accel OUTPUT_NAME kdpack_accel)
target_include_directories(kdpack_accel PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kdpack_accel PUBLIC kdpack_kernels TBB::tbb
                      PRIVATE $<BUILD_INTERFACE:kdpack_warnings>)
# Traversal statistics (KdTree::kStatsEnabled): PUBLIC so that every user of the headers
# agrees with the compiled library.
if(KDPACK_STATS)
  target_compile_definitions(kdpack_accel PUBLIC KDPACK_STATS=1)
endif()

# kdpack::kdpack: the umbrella most users link.
add_library(kdpack INTERFACE)
add_library(kdpack::kdpack ALIAS kdpack)
target_link_libraries(kdpack INTERFACE kdpack_accel kdpack_kernels)
