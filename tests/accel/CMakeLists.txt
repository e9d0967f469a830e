kdpack_add_test(kd_node_test SOURCES kd_node_test.cpp LIBS kdpack::accel LABELS "accel;fast")
# Label "concurrency" (make tsan): tests whose point is threads. kd_build_test builds in
# parallel and checks the tree against the serial one; scene_test queries one Scene from two
# threads.
kdpack_add_test(kd_build_test SOURCES kd_build_test.cpp LIBS kdpack::accel
                LABELS "accel;concurrency")
kdpack_add_test(kd_traverse_test SOURCES kd_traverse_test.cpp LIBS kdpack::accel LABELS "accel")
if(TARGET kdpack_tools)
  kdpack_add_test(kd_scenes_test SOURCES kd_scenes_test.cpp LIBS kdpack::accel kdpack::tools
                  LABELS "accel;scenes")
  kdpack_add_test(packet_test SOURCES packet_test.cpp LIBS kdpack::accel kdpack::tools
                  LABELS "accel")
  kdpack_add_test(group_test SOURCES group_test.cpp LIBS kdpack::accel kdpack::tools
                  LABELS "accel")
  kdpack_add_test(frustum_cull_test SOURCES frustum_cull_test.cpp LIBS kdpack::accel
                  kdpack::tools LABELS "accel")
endif()
kdpack_add_test(scene_test SOURCES scene_test.cpp LIBS kdpack::accel
                LABELS "accel;concurrency")
kdpack_add_test(stream_test SOURCES stream_test.cpp LIBS kdpack::accel LABELS "accel")
kdpack_add_test(stats_test SOURCES stats_test.cpp LIBS kdpack::accel LABELS "accel")
kdpack_add_test(kd_tree_io_test SOURCES kd_tree_io_test.cpp LIBS kdpack::accel LABELS "accel")
kdpack_add_test(geometry_test SOURCES geometry_test.cpp LIBS kdpack::accel LABELS "accel")
