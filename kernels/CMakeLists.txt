# kdpack::kernels: geometry kernels (scalar references and SIMD packets) and ISA dispatch.
add_library(kdpack_kernels STATIC
  src/isa.cpp
  src/polygon.cpp
  src/quadric.cpp
  src/triangle_accel.cpp
)
# The scalar triangle reference and the SIMD kernels must round identically (see
# docs/numerics.md, "SIMD vs scalar tolerances"): no multiply-add contraction in either.
set_property(SOURCE src/triangle_accel.cpp APPEND PROPERTY COMPILE_OPTIONS -ffp-contract=off)
add_library(kdpack::kernels ALIAS kdpack_kernels)
set_target_properties(kdpack_kernels PROPERTIES EXPORT_NAME kernels OUTPUT_NAME kdpack_kernels)
target_include_directories(kdpack_kernels PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(kdpack_kernels PUBLIC cxx_std_20)
target_link_libraries(kdpack_kernels PUBLIC xsimd PRIVATE $<BUILD_INTERFACE:kdpack_warnings>)
