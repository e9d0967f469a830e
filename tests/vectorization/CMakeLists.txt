# Vectorization guard, layer 4: instructions per ray and per test of the hot loops under
# callgrind, against a committed baseline per compiler family (docs/vectorization.md). The
# counts are exact and repeatable (no timing), so the guard can run on a loaded machine.
add_executable(kdpack-count-instructions count_instructions.cpp)
target_link_libraries(kdpack-count-instructions PRIVATE kdpack::bench_cases kdpack_warnings)
add_dependencies(kdpack_vectorization_tests kdpack-count-instructions)

# The ISAs valgrind 3.19 executes (it has no AVX-512: SIGILL). A family without a baseline,
# a missing valgrind, a non-Release build or a CPU without the ISA make the test SKIP, with
# the reason in its output (instruction_guard.py). Under RESOURCE_LOCK the three run one at a
# time, so that re-recording (make vectorization-baseline) never writes the file twice at once.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(WARNING "kdpack: python3 not found; the instruction-count guard is not registered")
  return()
endif()
string(TOLOWER "${CMAKE_CXX_COMPILER_ID}" family)
if(family STREQUAL "gnu")
  set(family gcc)
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" config)
foreach(isa scalar sse4 avx2)
  if(isa STREQUAL "scalar")
    set(flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${config}}")
  else()
    list(JOIN KDPACK_ISA_FLAGS_${isa} " " isa_flags)
    set(flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${config}} ${isa_flags}")
  endif()
  string(STRIP "${flags}" flags)
  add_test(NAME vectorization_instructions_${isa}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/instruction_guard.py
                   --binary $<TARGET_FILE:kdpack-count-instructions> --isa ${isa}
                   --family ${family}
                   "--compiler=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
                   "--flags=${flags}" --build-type $<CONFIG>
                   --baseline ${CMAKE_CURRENT_SOURCE_DIR}/instruction_baseline.json
                   --profiles ${CMAKE_CURRENT_BINARY_DIR}/callgrind-${isa})
  set_tests_properties(vectorization_instructions_${isa} PROPERTIES
                       LABELS "vectorization;instructions" SKIP_RETURN_CODE 77 TIMEOUT 180
                       RESOURCE_LOCK instruction_baseline)
endforeach()
