kdpack_add_test(vec_ray_test SOURCES vec_ray_test.cpp LIBS kdpack::kernels LABELS "kernels;fast")
kdpack_add_test(isa_test SOURCES isa_test.cpp LIBS kdpack::kernels LABELS "kernels;fast")
kdpack_add_test(sphere_test SOURCES sphere_test.cpp LIBS kdpack::kernels LABELS "kernels;fast")
