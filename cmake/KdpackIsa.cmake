# Per-ISA compile flags. The library itself is compiled for baseline x86-64 so that it loads
# on any CPU; only the translation units named here get wider instruction sets, and the
# run-time dispatcher (kernels/src/isa.cpp) decides which of them may run.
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
foreach(isa sse4 avx2 avx512)
  list(APPEND KDPACK_ISA_FLAGS_${isa} -ffp-contract=off)
endforeach()

# kdpack_isa_sources(<isa> <file>...): compile the given sources with <isa>'s flags.
function(kdpack_isa_sources isa)
  set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS "${KDPACK_ISA_FLAGS_${isa}}")
endfunction()
