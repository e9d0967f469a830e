# kdpack::kernels: geometry kernels (scalar references and SIMD packets) and ISA dispatch.
# Public headers (installed): include/kdpack/. Private: src/, including src/simd/, the xsimd
# kernels every SIMD TU of kdpack (kernels, traversal, tests) is built from.
add_library(kdpack_kernels STATIC
  src/isa.cpp
  src/polygon.cpp
  src/quadric.cpp
  src/triangle_accel.cpp
  src/simd/dispatch.cpp
  src/simd/scalar_kernels.cpp
)
# The scalar references and the SIMD kernels must round identically (see docs/numerics.md,
# "SIMD vs scalar tolerances"): no multiply-add contraction in either.
set_property(SOURCE src/triangle_accel.cpp src/simd/scalar_kernels.cpp APPEND PROPERTY
             COMPILE_OPTIONS -ffp-contract=off)

# The private headers, for the library's own per-ISA TUs, the traversal and the tests; never
# installed. xsimd is header-only and appears only here, so it is not part of the installed
# interface.
add_library(kdpack_kernels_private INTERFACE)
target_include_directories(kdpack_kernels_private INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src
                                                            ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kdpack_kernels_private INTERFACE xsimd)

# The kernel entry points, one OBJECT library per ISA (kdpack_kernels_sse4, _avx2, _avx512)
# generated from one template (cmake/KdpackIsa.cmake); their objects go into kdpack_kernels.
kdpack_add_isa_objects(kdpack_kernels TEMPLATE src/simd/isa_kernels.cpp.in
                       LIBS kdpack_kernels_private)
target_sources(kdpack_kernels PRIVATE ${kdpack_kernels_OBJECTS})

add_library(kdpack::kernels ALIAS kdpack_kernels)
set_target_properties(kdpack_kernels PROPERTIES EXPORT_NAME kernels OUTPUT_NAME kdpack_kernels)
target_include_directories(kdpack_kernels PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(kdpack_kernels PUBLIC cxx_std_20)
target_link_libraries(kdpack_kernels PRIVATE $<BUILD_INTERFACE:kdpack_kernels_private>
                                             $<BUILD_INTERFACE:kdpack_warnings>)
