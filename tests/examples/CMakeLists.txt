# The README's minimal example runs as a test, and its printed hits are checked line by line.
# examples/ builds kdpack-minimal when KDPACK_BUILD_EXAMPLES is ON; otherwise build it here.
if(NOT KDPACK_BUILD_EXAMPLES)
  add_executable(kdpack-minimal ${PROJECT_SOURCE_DIR}/examples/minimal.cpp)
  target_link_libraries(kdpack-minimal PRIVATE kdpack::kdpack kdpack_warnings)
endif()
add_test(NAME example_minimal COMMAND kdpack-minimal)
# The expected hits follow from the geometry in minimal.cpp (see its comments).
string(CONCAT minimal_expected
  "packet lane 0: prim 2 at t = 1.000\n"
  "packet lane 1: prim 0 at t = 2.000\n"
  "packet lane 2: prim 1 at t = 2.000\n"
  "packet lane 3: miss\n"
  "ray: prim 0 at t = 1.000, u = 0.500, v = 0.200\n"
  "shadow ray blocked: yes\n")
set_tests_properties(example_minimal PROPERTIES LABELS "examples" TIMEOUT 30
                     PASS_REGULAR_EXPRESSION "^${minimal_expected}$")

# kdpack-render on a 28-triangle scene kept in the repository (floor, wall, two cubes), so
# these run without the shared meshes. Each takes well under a second.
if(KDPACK_BUILD_EXAMPLES AND KDPACK_WITH_TOOLS AND KDPACK_WITH_EMBREE)
  set(render_args --scene ${CMAKE_CURRENT_SOURCE_DIR}/data/blocks.obj --width 64 --height 64
                  --camera=4,3,5,0,0.5,0,45 --no-progress)
  # kdpack and Embree render the same rays: fewer than 10 of the 4096 pixels may differ, with
  # AO and with the path tracer (same random numbers per pixel, so the paths only part where a
  # hit differs). The path-traced scene has a second geometry (a pyramid, geom_id 1, another
  # albedo): a backend that numbered the geometries otherwise would differ in the primary
  # triangle of every pyramid pixel.
  add_test(NAME example_render_diff
           COMMAND kdpack-render ${render_args} --mode ao --diff
                   -o ${CMAKE_CURRENT_BINARY_DIR}/blocks.png)
  set_tests_properties(example_render_diff PROPERTIES LABELS "examples" TIMEOUT 60
                       PASS_REGULAR_EXPRESSION "\ndiff: [0-9] of 4096 pixels differ")
  add_test(NAME example_render_path_diff
           COMMAND kdpack-render ${render_args}
                   --scene ${CMAKE_CURRENT_SOURCE_DIR}/data/pyramid.obj --bounces 3 --spp 2 --diff -o ${CMAKE_CURRENT_BINARY_DIR}/blocks-path.png)
  string(CONCAT path_diff_expected
    "geom_id 0: blocks.*geom_id 1: pyramid.*2 geometries.*3 bounce.*"
    "\ndiff: [0-9] of 4096 pixels differ.*\ndiff: [0-9] pixels have a different primary")
  set_tests_properties(example_render_path_diff PROPERTIES LABELS "examples" TIMEOUT 60
                       PASS_REGULAR_EXPRESSION "${path_diff_expected}")
  # The step heat map counts with the query context's stats in the default build.
  add_test(NAME example_render_steps
           COMMAND kdpack-render ${render_args} --debug steps
                   -o ${CMAKE_CURRENT_BINARY_DIR}/blocks-steps.png)
  set_tests_properties(example_render_steps PROPERTIES LABELS "examples" TIMEOUT 60
                       PASS_REGULAR_EXPRESSION
                       "steps \\(inner nodes \\+ leaves\\) per pixel: min [0-9]+, .*max [1-9]")
  # An output that cannot be written (below a file: ENOTDIR) and an empty --scene are errors
  # (status 2) before the scene is loaded.
  kdpack_add_cli_test(example_render_unwritable_output EXIT 2
                      MATCH "--output: cannot write .*Not a directory" NO_MATCH "scene: .*loaded"
                      LABELS "examples"
                      COMMAND $<TARGET_FILE:kdpack-render> ${render_args}
                              -o ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt/blocks.png)
  kdpack_add_cli_test(example_render_empty_scene EXIT 2 MATCH "--scene: empty path"
                      NO_MATCH "scene: .*loaded" LABELS "examples"
                      COMMAND $<TARGET_FILE:kdpack-render> --scene= --no-progress)
  # --bounces: an integer in [0, 64], and only for the path tracer.
  foreach(bad -1 abc 65 2.5)
    kdpack_add_cli_test(example_render_bounces_${bad} EXIT 2
                        MATCH "--bounces must be an integer in \\[0, 64\\], not '${bad}'"
                        NO_MATCH "scene: .*loaded" LABELS "examples"
                        COMMAND $<TARGET_FILE:kdpack-render> ${render_args} --bounces=${bad})
  endforeach()
  kdpack_add_cli_test(example_render_bounces_with_ao EXIT 2 MATCH "--bounces needs --mode path"
                      NO_MATCH "scene: .*loaded" LABELS "examples"
                      COMMAND $<TARGET_FILE:kdpack-render> ${render_args} --mode ao --bounces 1)
  # kdpack-render takes no positional arguments: a stray one is an error, not ignored.
  kdpack_add_cli_test(example_render_stray_argument EXIT 2 MATCH "unexpected argument 'extra'"
                      NO_MATCH "scene: .*loaded" LABELS "examples"
                      COMMAND $<TARGET_FILE:kdpack-render> extra --no-progress)
endif()
