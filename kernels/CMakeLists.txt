# kdpack::kernels: geometry kernels (scalar references and SIMD packets) and ISA dispatch.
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

# One OBJECT library per ISA (kdpack_simd_sse4, _avx2, _avx512), each a single TU with that
# ISA's flags (which include -ffp-contract=off, cmake/KdpackIsa.cmake); their objects go into
# kdpack_kernels, and tests can objdump them through
# $<TARGET_OBJECTS:kdpack_simd_<isa>>.
foreach(isa sse4 avx2 avx512)
  add_library(kdpack_simd_${isa} OBJECT src/simd/isa_${isa}.cpp)
  kdpack_isa_sources(${isa} src/simd/isa_${isa}.cpp)
  target_include_directories(kdpack_simd_${isa} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_features(kdpack_simd_${isa} PRIVATE cxx_std_20)
  target_link_libraries(kdpack_simd_${isa} PRIVATE xsimd kdpack_warnings)
  target_sources(kdpack_kernels PRIVATE $<TARGET_OBJECTS:kdpack_simd_${isa}>)
endforeach()
add_library(kdpack::kernels ALIAS kdpack_kernels)
set_target_properties(kdpack_kernels PROPERTIES EXPORT_NAME kernels OUTPUT_NAME kdpack_kernels)
target_include_directories(kdpack_kernels PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(kdpack_kernels PUBLIC cxx_std_20)
target_link_libraries(kdpack_kernels PUBLIC xsimd PRIVATE $<BUILD_INTERFACE:kdpack_warnings>)
