# kdpack::accel: the SAH kd-tree (build, flattened layout, traversal) and the Scene facade.
# Public headers (installed): include/kdpack/ (Scene, queries, build options). Private: src/
# (the tree, its nodes and builder, the per-ISA packet traversal in src/traversal/).
add_library(kdpack_accel STATIC
  src/kd_build_binned.cpp
  src/kd_build_events.cpp
  src/kd_clip.cpp
  src/kd_flatten.cpp
  src/kd_memory.cpp
  src/kd_traverse.cpp
  src/kd_tree.cpp
  src/kd_tree_io.cpp
  src/scene.cpp
  src/stream.cpp
)

# The single-ray traversal runs the scalar reference test inline (triangle_test.hpp): no
# multiply-add contraction, so it rounds like the SIMD kernels whatever the global flags.
set_property(SOURCE src/kd_traverse.cpp APPEND PROPERTY COMPILE_OPTIONS -ffp-contract=off)

# The private headers, for the per-ISA traversal, the tests and in-tree tools that inspect
# the tree (kdpack::internal); never installed.
add_library(kdpack_accel_private INTERFACE)
target_include_directories(kdpack_accel_private INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src
                                                          ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kdpack_accel_private INTERFACE kdpack_kernels_private)

# Packet traversal, one OBJECT library per ISA (kdpack_traversal_sse4, _avx2, _avx512)
# generated from one template; the vectorization guard inspects them (tests/simd).
kdpack_add_isa_objects(kdpack_traversal TEMPLATE src/traversal/traversal_isa.cpp.in
                       LIBS kdpack_accel_private)
target_sources(kdpack_accel PRIVATE ${kdpack_traversal_OBJECTS})

add_library(kdpack::accel ALIAS kdpack_accel)
set_target_properties(kdpack_accel PROPERTIES EXPORT_NAME accel OUTPUT_NAME kdpack_accel)
target_include_directories(kdpack_accel PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kdpack_accel PUBLIC kdpack_kernels
                      PRIVATE TBB::tbb $<BUILD_INTERFACE:kdpack_accel_private>
                              $<BUILD_INTERFACE:kdpack_warnings>)

# kdpack::kdpack: the umbrella most users link.
add_library(kdpack INTERFACE)
add_library(kdpack::kdpack ALIAS kdpack)
target_link_libraries(kdpack INTERFACE kdpack_accel kdpack_kernels)

# kdpack::internal: the library plus its private headers, for tests, fuzzers and in-tree
# tools; not installed, not exported.
add_library(kdpack_internal INTERFACE)
add_library(kdpack::internal ALIAS kdpack_internal)
target_link_libraries(kdpack_internal INTERFACE kdpack kdpack_accel_private)
