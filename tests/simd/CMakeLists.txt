# SIMD core: precomputed triangles, packets, per-ISA kernels and their scalar equivalence.
kdpack_add_test(triangle_accel_test SOURCES triangle_accel_test.cpp LIBS kdpack::kernels
                LABELS "simd;fast")

# Vectorization guard, layer 1: every SIMD kernel against its scalar reference, bit for bit,
# for every ISA this machine runs. Compiled with -ffp-contract=off like the kernels, so the
# inline scalar references (slab.hpp, sphere.hpp) round the same way here.
set(KDPACK_EQUIVALENCE_TESTS triangle_equivalence_test convex_equivalence_test)
foreach(test ${KDPACK_EQUIVALENCE_TESTS})
  kdpack_add_test(${test} SOURCES ${test}.cpp LIBS kdpack::kernels
                  LABELS "vectorization;simd" TIMEOUT 60)
  set_property(SOURCE ${test}.cpp APPEND PROPERTY COMPILE_OPTIONS -ffp-contract=off)
endforeach()

# Memory packets are byte-compatible with Embree's RTCRayN/RTCHitN (the only test that links
# Embree in this folder).
if(KDPACK_WITH_EMBREE)
  find_package(embree 3.13 CONFIG REQUIRED)
  kdpack_add_test(packet_layout_test SOURCES packet_layout_test.cpp LIBS kdpack::kernels embree
                  LABELS "simd;fast")
endif()

# The xsimd 8.1 shims, checked once per ISA (each checks TU with its ISA's flags).
kdpack_add_test(shims_test SOURCES shims_test.cpp shims_sse4.cpp shims_avx2.cpp
                shims_avx512.cpp LIBS kdpack::kernels LABELS "vectorization;simd" TIMEOUT 60)
foreach(isa sse4 avx2 avx512)
  kdpack_isa_sources(${isa} shims_${isa}.cpp)
endforeach()

# Vectorization guard, layer 2: the object code of each ISA's entry points holds packed
# single-precision arithmetic of that ISA's width in its loops and calls nothing out of line
# (check_vectorization.cmake, docs/vectorization.md). An unoptimized build calls every xsimd
# operator out of line by design, so Debug builds do not register it.
find_program(KDPACK_OBJDUMP NAMES objdump DOC "objdump used by the vectorization code check")
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  message(STATUS "kdpack: vectorization code check not registered (Debug build is unoptimized)")
elseif(NOT KDPACK_OBJDUMP)
  message(WARNING "kdpack: objdump not found; the vectorization code check is not registered")
else()
  foreach(isa sse4 avx2 avx512)
    add_test(NAME vectorization_code_${isa}
             COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${KDPACK_OBJDUMP}
                     -DOBJECT=$<TARGET_OBJECTS:kdpack_simd_${isa}> -DISA=${isa}
                     -DENTRY_POINTS=${PROJECT_SOURCE_DIR}/kernels/include/kdpack/simd/entry_points.inc
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_vectorization.cmake)
    set_tests_properties(vectorization_code_${isa} PROPERTIES LABELS "vectorization;simd"
                         TIMEOUT 60)
  endforeach()
endif()

kdpack_add_test(dispatch_test SOURCES dispatch_test.cpp LIBS kdpack::kernels
                LABELS "vectorization;simd;fast")

# Watertight kernels (Woop, Benthin & Wald 2013): the scalar reference, and the SIMD shapes
# instantiated per ISA in watertight_<isa>.cpp against it, bit for bit.
kdpack_add_test(watertight_equivalence_test SOURCES watertight_equivalence_test.cpp
                watertight_sse4.cpp watertight_avx2.cpp watertight_avx512.cpp
                LIBS kdpack::kernels LABELS "vectorization;simd" TIMEOUT 120)
set_property(SOURCE watertight_equivalence_test.cpp APPEND PROPERTY COMPILE_OPTIONS
             -ffp-contract=off)
foreach(isa sse4 avx2 avx512)
  kdpack_isa_sources(${isa} watertight_${isa}.cpp)
endforeach()
