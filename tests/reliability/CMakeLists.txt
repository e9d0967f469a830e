# Reliability (docs/robustness.md): bad input, watertightness and kd-tree robustness, and the
# regression tests of fuzzer findings. Label "reliability"; the 10^6-triangle gates are "slow".
kdpack_add_test(bad_input_test SOURCES bad_input_test.cpp LIBS kdpack::kdpack
                LABELS "reliability" TIMEOUT 300)
kdpack_add_test(watertight_gates_test SOURCES watertight_gates_test.cpp LIBS kdpack::kdpack
                LABELS "reliability" TIMEOUT 300)
kdpack_add_test(watertight_gates_slow_test SOURCES watertight_gates_slow_test.cpp
                LIBS kdpack::kdpack LABELS "reliability;slow" TIMEOUT 1800)
kdpack_add_test(kd_robustness_test SOURCES kd_robustness_test.cpp LIBS kdpack::kdpack
                LABELS "reliability" TIMEOUT 300)
kdpack_add_test(watertight_scene_test SOURCES watertight_scene_test.cpp LIBS kdpack::kdpack
                LABELS "reliability" TIMEOUT 300)
if(TARGET kdpack_tools)
  kdpack_add_test(memory_limit_test SOURCES memory_limit_test.cpp LIBS kdpack::kdpack kdpack::tools
                  LABELS "reliability;fast")
endif()
kdpack_add_test(floor_test SOURCES floor_test.cpp LIBS kdpack::kdpack TBB::tbb
                LABELS "reliability" TIMEOUT 300)
target_include_directories(floor_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/accel)
kdpack_add_test(misaligned_packet_test SOURCES misaligned_packet_test.cpp LIBS kdpack::kdpack
                LABELS "reliability;fast")
