# Vectorization guard, layer 4: instructions per ray and per test of the hot loops under
# callgrind, against a committed baseline per compiler family (docs/vectorization.md). The
# counts are exact and repeatable (no timing), so the guard can run on a loaded machine.
add_executable(kdpack-count-instructions count_instructions.cpp)
target_link_libraries(kdpack-count-instructions PRIVATE kdpack::bench_cases kdpack_warnings)
add_dependencies(kdpack_vectorization_tests kdpack-count-instructions)
