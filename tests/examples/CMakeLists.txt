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
