find_package(ZLIB REQUIRED)

kdpack_add_test(mesh_io_test SOURCES mesh_io_test.cpp LIBS kdpack::tools ZLIB::ZLIB
                LABELS "tools;fast")
# Gzip bombs, lying counts and memory limits; each load in a forked child whose peak memory
# is measured on its own.
kdpack_add_test(mesh_io_limits_test SOURCES mesh_io_limits_test.cpp LIBS kdpack::tools
                ZLIB::ZLIB LABELS "tools;fast")
kdpack_add_test(shared_scenes_test SOURCES shared_scenes_test.cpp LIBS kdpack::tools
                LABELS "tools;fast")
kdpack_add_test(procedural_test SOURCES procedural_test.cpp LIBS kdpack::tools
                LABELS "tools;fast")
kdpack_add_test(embree_ray_test SOURCES embree_ray_test.cpp LIBS kdpack::tools
                LABELS "tools;fast")
if(KDPACK_WITH_EMBREE)
  kdpack_add_test(embree_scene_test SOURCES embree_scene_test.cpp LIBS kdpack::tools
                  LABELS "tools;fast")
endif()
kdpack_add_test(parallel_test SOURCES parallel_test.cpp LIBS kdpack::tools
                LABELS "tools;fast;concurrency")
kdpack_add_test(camera_workloads_test SOURCES camera_workloads_test.cpp LIBS kdpack::tools
                LABELS "tools;fast")
kdpack_add_test(progress_test SOURCES progress_test.cpp LIBS kdpack::tools LABELS "tools;fast")
kdpack_add_test(pixel_order_test SOURCES pixel_order_test.cpp LIBS kdpack::tools
                LABELS "tools;fast")

# kdpack-views' command line: --help, bad sizes and paths are exit status 2 with a message,
# and an output folder that cannot be written is found before any scene is rendered.
if(TARGET kdpack-views)
  set(views $<TARGET_FILE:kdpack-views>)
  set(unwritable ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt/views) # below a file: ENOTDIR
  kdpack_add_cli_test(views_help EXIT 0 MATCH "Usage:.*--size" ABSENT "--help"
                      LABELS "tools;fast" COMMAND ${views} --help)
  kdpack_add_cli_test(views_negative_size EXIT 2 MATCH "--size must lie in \\[1, 4096\\], not -1"
                      LABELS "tools;fast" COMMAND ${views} --out out --size=-1)
  kdpack_add_cli_test(views_negative_size_positional EXIT 2 MATCH "kdpack-views: .*see --help"
                      LABELS "tools;fast" COMMAND ${views} out -1)
  kdpack_add_cli_test(views_size_zero EXIT 2 MATCH "--size must lie in .*, not 0"
                      ABSENT "out/default.png" LABELS "tools;fast" COMMAND ${views} out 0)
  kdpack_add_cli_test(views_word_size EXIT 2 MATCH "abc.* failed to parse" ABSENT "out"
                      LABELS "tools;fast" COMMAND ${views} out abc)
  kdpack_add_cli_test(views_unwritable_out EXIT 2 MATCH "--out: cannot write .*Not a directory"
                      NO_MATCH "pixels hit" LABELS "tools;fast"
                      COMMAND ${views} ${unwritable} 16)
  kdpack_add_cli_test(views_empty_scene EXIT 2 MATCH "--scene: empty path" LABELS "tools;fast"
                      COMMAND ${views} --out out --scene=)
  kdpack_add_cli_test(views_camera_without_scene EXIT 2 MATCH "--camera needs --scene"
                      LABELS "tools;fast" COMMAND ${views} out 16 --camera=4,3,5,0,0.5,0,45)
  kdpack_add_cli_test(views_one_mesh EXIT 0 MATCH "blocks: 28 triangles.* -> out/blocks.png"
                      LABELS "tools;fast"
                      COMMAND ${views} out 16 ${PROJECT_SOURCE_DIR}/tests/examples/data/blocks.obj
                              4,3,5,0,0.5,0,45)
endif()
