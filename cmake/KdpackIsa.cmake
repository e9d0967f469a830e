# Per-ISA compile flags. The library itself is compiled for baseline x86-64 so that it loads
# on any CPU; only the translation units named here get wider instruction sets, and the
# run-time dispatcher (kernels/src/isa.cpp) decides which of them may run.
set(KDPACK_ISA_FLAGS_sse4 -msse4.2 -mpopcnt)
set(KDPACK_ISA_FLAGS_avx2 -mavx2 -mfma -mbmi -mbmi2 -mf16c -mpopcnt)
set(KDPACK_ISA_FLAGS_avx512 -mavx512f -mavx512dq -mavx512bw -mavx512vl -mavx512cd
    -mavx2 -mfma -mbmi -mbmi2 -mf16c -mpopcnt)

# kdpack_isa_sources(<isa> <file>...): compile the given sources with <isa>'s flags.
function(kdpack_isa_sources isa)
  set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS "${KDPACK_ISA_FLAGS_${isa}}")
endfunction()
