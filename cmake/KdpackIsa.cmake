# The ISA registry, CMake half: the SIMD ISAs kdpack builds and each one's compile flags, and
# the one loop that compiles a translation unit per ISA from a template. The C++ half (the
# xsimd arch and width of each ISA) is kernels/src/simd/isa_traits.hpp; kernels/src/isa.cpp
# detects at run time which of them this CPU and OS can run. The rest of the library is
# compiled for baseline x86-64, so that it loads on any CPU.
set(KDPACK_SIMD_ISAS sse4 avx2 avx512)

set(KDPACK_ISA_FLAGS_sse4 -msse4.2 -mpopcnt)
set(KDPACK_ISA_FLAGS_avx2 -mavx2 -mfma -mbmi -mbmi2 -mf16c -mpopcnt)
set(KDPACK_ISA_FLAGS_avx512 -mavx512f -mavx512dq -mavx512bw -mavx512vl -mavx512cd
    -mavx2 -mfma -mbmi -mbmi2 -mf16c -mpopcnt)
# GCC 12's AVX-512 intrinsics (_mm512_sqrt_ps, _mm512_min_ps, ...) trip a false
# -Wmaybe-uninitialized on their _mm512_undefined_ps() operand (GCC bug 105593, fixed in 13).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND KDPACK_ISA_FLAGS_avx512 -Wno-maybe-uninitialized)
endif()
# No multiply-add contraction in any per-ISA TU (GCC contracts a * b + c into FMA by default,
# even with -std=c++20): SIMD kernels then round exactly like the scalar references, so their
# results are bit-identical (docs/numerics.md, "SIMD vs scalar tolerances").
foreach(isa ${KDPACK_SIMD_ISAS})
  list(APPEND KDPACK_ISA_FLAGS_${isa} -ffp-contract=off)
  # A compiler engineer's hook: extra flags for one ISA's TUs only (kernels, traversal and the
  # tests' per-ISA checks), e.g. -DKDPACK_ISA_EXTRA_FLAGS_avx2=-fno-inline to see what the
  # vectorization guard says when one ISA's hot loops stop inlining (docs/vectorization.md).
  set(KDPACK_ISA_EXTRA_FLAGS_${isa} "" CACHE STRING "Extra compile flags for the ${isa} TUs")
  list(APPEND KDPACK_ISA_FLAGS_${isa} ${KDPACK_ISA_EXTRA_FLAGS_${isa}})
endforeach()

# kdpack_add_isa_objects(<prefix> TEMPLATE <file.cpp.in> [INCLUDES <dir>...] [LIBS <target>...])
#
# For every ISA of the registry: generates <build>/<prefix>_<isa>.cpp from the template, with
# @KDPACK_ISA@ replaced by the ISA's name (sse4, avx2, avx512 = the kdpack::Isa enumerators),
# and compiles it as the OBJECT library <prefix>_<isa> with that ISA's flags. Sets
# <prefix>_OBJECTS in the caller's scope to the objects of all ISAs (for target_sources), and
# each object library can be inspected through $<TARGET_OBJECTS:<prefix>_<isa>> (the
# vectorization guard, tests/simd/check_vectorization.cmake).
function(kdpack_add_isa_objects prefix)
  cmake_parse_arguments(ARG "" "TEMPLATE" "INCLUDES;LIBS" ${ARGN})
  set(objects "")
  foreach(isa ${KDPACK_SIMD_ISAS})
    set(KDPACK_ISA ${isa})
    set(source ${CMAKE_CURRENT_BINARY_DIR}/${prefix}_${isa}.cpp)
    configure_file(${ARG_TEMPLATE} ${source} @ONLY)
    add_library(${prefix}_${isa} OBJECT ${source})
    target_compile_options(${prefix}_${isa} PRIVATE ${KDPACK_ISA_FLAGS_${isa}})
    target_compile_features(${prefix}_${isa} PRIVATE cxx_std_20)
    target_include_directories(${prefix}_${isa} PRIVATE ${ARG_INCLUDES})
    target_link_libraries(${prefix}_${isa} PRIVATE ${ARG_LIBS} kdpack_warnings)
    list(APPEND objects $<TARGET_OBJECTS:${prefix}_${isa}>)
  endforeach()
  set(${prefix}_OBJECTS ${objects} PARENT_SCOPE)
endfunction()
