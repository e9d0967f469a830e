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
