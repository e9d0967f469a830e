# SIMD core: precomputed triangles, packets, per-ISA kernels and their scalar equivalence.
kdpack_add_test(triangle_accel_test SOURCES triangle_accel_test.cpp LIBS kdpack::kernels
                LABELS "simd;fast")
