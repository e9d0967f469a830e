find_package(ZLIB REQUIRED)

kdpack_add_test(mesh_io_test SOURCES mesh_io_test.cpp LIBS kdpack::support ZLIB::ZLIB
                LABELS "support;fast")
# Gzip bombs, lying counts and memory limits; each load in a forked child whose peak memory
# is measured on its own.
kdpack_add_test(mesh_io_limits_test SOURCES mesh_io_limits_test.cpp LIBS kdpack::support
                ZLIB::ZLIB LABELS "support;fast")
kdpack_add_test(shared_scenes_test SOURCES shared_scenes_test.cpp LIBS kdpack::support
                LABELS "support;fast")
kdpack_add_test(procedural_test SOURCES procedural_test.cpp LIBS kdpack::support
                LABELS "support;fast")
kdpack_add_test(embree_ray_test SOURCES embree_ray_test.cpp LIBS kdpack::support
                LABELS "support;fast")
if(KDPACK_WITH_EMBREE)
  kdpack_add_test(embree_scene_test SOURCES embree_scene_test.cpp LIBS kdpack::support
                  LABELS "support;fast")
endif()
kdpack_add_test(parallel_test SOURCES parallel_test.cpp LIBS kdpack::kdpack LABELS "support;fast")
kdpack_add_test(camera_workloads_test SOURCES camera_workloads_test.cpp LIBS kdpack::support
                LABELS "support;fast")
