# Vectorization guard, layer 2: inspects the object code of one ISA's kernels.
#
#   cmake -DOBJDUMP=<objdump> -DOBJECT=<isa_<isa>.cpp.o> -DISA=<sse4|avx2|avx512>
#         -DENTRY_POINTS=<kernels/include/kdpack/simd/entry_points.inc> -P check_vectorization.cmake
#
# For every entry point declared in entry_points.inc, finds the function
# kdpack::simd::<ISA>::<kernel> in `objdump -d -r -C` of OBJECT and fails unless
#   1. it contains packed single-precision arithmetic (add/sub/mul/div/min/max/sqrt/rcp/rsqrt,
#      FMA forms) on registers of the ISA's width (xmm for sse4, ymm for avx2, zmm for avx512):
#      at least kMinLoopOps of them inside its loops for kernels that loop over a span of
#      triangles or blocks, at least kMinBodyOps in the body of the others (box, sphere);
#   2. it transfers control to no other function: no `call` (direct or indirect) and no tail
#      `jmp` out of the function, except to the names in kAllowedCalls.
# "Its loops" are the address ranges spanned by its backward branches, which is where GCC and
# Clang place a loop body whatever the block order. The body includes the function's
# `[clone .cold]` part (unlikely paths moved to .text.unlikely).
# Prints one summary line per kernel; exits with an error if any kernel fails.
cmake_minimum_required(VERSION 3.25)

# Floors well below what the kernels contain (with GCC 12 and Clang 14 at -O1..-O3: 23 packed
# operations in each triangle loop, 15-27 in the box, 37-42 in the sphere; FMA contraction
# would merge about 9 of the 23): low enough that instruction selection, contraction or
# unrolling choices cannot trip them, high enough that a loop whose triangle test fell back
# to scalar code fails even when the packet set-up around it (3 packed divisions) did not.
set(kMinLoopOps 8)
set(kMinBodyOps 4)
# __stack_chk_fail: hardened toolchains (e.g. Ubuntu's default -fstack-protector-strong) call
# it on the failing exit path of functions with stack arrays; it is never in a loop.
set(kAllowedCalls __stack_chk_fail)

foreach(var OBJDUMP OBJECT ISA ENTRY_POINTS)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_vectorization: -D${var}=... is required")
  endif()
endforeach()
if(ISA STREQUAL "sse4")
  set(reg xmm)
elseif(ISA STREQUAL "avx2")
  set(reg ymm)
elseif(ISA STREQUAL "avx512")
  set(reg zmm)
else()
  message(FATAL_ERROR "check_vectorization: ISA must be sse4, avx2 or avx512, not '${ISA}'")
endif()

# The kernels to check: every function declared in entry_points.inc (declarations end with
# ';'); those taking a std::span loop over it.
file(READ "${ENTRY_POINTS}" decls)
string(REGEX REPLACE "//[^\n]*" "" decls "${decls}")
set(kernels "")
foreach(decl IN LISTS decls) # the file's ';' split it into declarations
  if(decl MATCHES "([a-z_0-9]+)\\(")
    set(name "${CMAKE_MATCH_1}")
    list(APPEND kernels ${name})
    set(loops_${name} FALSE)
    foreach(class xmm ymm zmm)
      set(count_${name}_${class} 0)
    endforeach()
    if(decl MATCHES "std::span")
      set(loops_${name} TRUE)
    endif()
  endif()
endforeach()
if(NOT kernels)
  message(FATAL_ERROR "check_vectorization: no entry points found in ${ENTRY_POINTS}")
endif()

execute_process(COMMAND "${OBJDUMP}" -d -r --no-show-raw-insn -C "${OBJECT}"
                OUTPUT_VARIABLE dump ERROR_VARIABLE dump_error RESULT_VARIABLE dump_result)
if(NOT dump_result EQUAL 0)
  message(FATAL_ERROR "check_vectorization: ${OBJDUMP} failed on ${OBJECT}: ${dump_error}")
endif()
# Make the dump a CMake list of lines: protect ';' and the list-quoting brackets first.
string(REPLACE ";" "," dump "${dump}")
string(REPLACE "[" "(" dump "${dump}")
string(REPLACE "]" ")" dump "${dump}")
string(REPLACE "\n" ";" dump "${dump}")

set(arith_re "^v?(add|sub|mul|div|min|max|sqrt|rcp|rsqrt|rcp14|rsqrt14|rcp28|rsqrt28|addsub|hadd|hsub|fn?madd(132|213|231)|fn?msub(132|213|231)|fmaddsub(132|213|231)|fmsubadd(132|213|231))ps$")
set(prefix_re "^(bnd|notrack|lock|rep|repz|repnz|data16|cs|ds) +")

set(current "") # kernel whose body is being read ("" outside the kernels)
set(last_branch "")
foreach(line IN LISTS dump)
  if(line MATCHES "^[0-9a-f]+ <(.*)>:$")
    # A symbol: one of our kernels (or its cold part), or some other function.
    set(symbol "${CMAKE_MATCH_1}")
    set(current "")
    if(symbol MATCHES "^kdpack::simd::${ISA}::([a-z_0-9]+)\\(")
      set(name "${CMAKE_MATCH_1}")
      if(name IN_LIST kernels)
        set(current ${name})
        set(cold FALSE)
        if(symbol MATCHES "\\(clone \\.cold\\)$")
          set(cold TRUE)
        else()
          set(found_${name} TRUE)
        endif()
      endif()
    endif()
    set(last_branch "")
  elseif(current STREQUAL "")
    continue()
  elseif(line MATCHES "^ +([0-9a-f]+):\t(.*)$")
    math(EXPR pc "0x${CMAKE_MATCH_1}")
    set(insn "${CMAKE_MATCH_2}")
    string(REGEX REPLACE "${prefix_re}" "" insn "${insn}")
    # (REGEX REPLACE re-applies '^' after each match, so split with MATCHES.)
    string(REGEX MATCH "^[a-z0-9.]+" mnemonic "${insn}")
    set(operands "")
    if(insn MATCHES "^[a-z0-9.]+ +(.*)$")
      set(operands "${CMAKE_MATCH_1}")
    endif()
    set(last_branch "")
    if(mnemonic MATCHES "${arith_re}")
      if(operands MATCHES "%([xyz]mm)")
        set(class ${CMAKE_MATCH_1})
        math(EXPR count_${current}_${class} "${count_${current}_${class}} + 1")
        if(class STREQUAL reg AND NOT cold)
          list(APPEND ops_${current} ${pc})
        endif()
      endif()
    elseif(mnemonic MATCHES "^call")
      # Target: the relocation that follows (unresolved in an object file), else the operand.
      list(APPEND calls_${current} "${operands}")
      set(last_branch call)
    elseif(mnemonic MATCHES "^j" AND NOT operands MATCHES "^\\*")
      # A direct jump stays in the function unless a relocation follows (another section:
      # our cold part, or a tail call) or it names another function. Indirect jumps are
      # switch tables.
      set(last_branch jump)
      if(operands MATCHES "^[0-9a-f]+ <(.*)>$"
         AND NOT CMAKE_MATCH_1 MATCHES "^kdpack::simd::${ISA}::${current}\\(")
        list(APPEND calls_${current} "${operands}")
      endif()
    endif()
    # Backward branches (to a lower address in the same section) close a loop.
    if(mnemonic MATCHES "^j" AND NOT cold AND operands MATCHES "^([0-9a-f]+) <")
      math(EXPR target_pc "0x${CMAKE_MATCH_1}")
      if(target_pc LESS_EQUAL pc)
        list(APPEND loops_from_${current} ${target_pc})
        list(APPEND loops_to_${current} ${pc})
      endif()
    endif()
  elseif(line MATCHES "^\t+[0-9a-f]+: R_X86_64_[A-Z0-9_]+\t(.*)$" AND last_branch)
    # The relocation of the call/jmp just read: its real target.
    set(target "${CMAKE_MATCH_1}")
    string(REGEX REPLACE "[-+]0x[0-9a-f]+$" "" target "${target}")
    if(last_branch STREQUAL "call")
      list(POP_BACK calls_${current})
      list(APPEND calls_${current} "${target}")
    elseif(target MATCHES "^\\.text\\.unlikely"
           OR target MATCHES "^kdpack::simd::${ISA}::${current}\\(.*\\(clone \\.cold\\)$")
      # A jump into the function's own cold part: not a call.
    else()
      list(APPEND calls_${current} "${target}")
    endif()
    set(last_branch "")
  endif()
endforeach()

set(failures 0)
message(STATUS "vectorization check of ${ISA} (${reg}) in ${OBJECT}")
foreach(name IN LISTS kernels)
  set(problems "")
  if(NOT found_${name})
    string(APPEND problems " symbol kdpack::simd::${ISA}::${name} not found;")
  endif()
  set(ops ${count_${name}_${reg}})
  set(other "")
  foreach(class xmm ymm zmm)
    if(NOT class STREQUAL reg AND count_${name}_${class})
      string(APPEND other " ${class}:${count_${name}_${class}}")
    endif()
  endforeach()
  # Packed operations of the right width inside the loop ranges.
  set(in_loops 0)
  foreach(op IN LISTS ops_${name})
    set(index 0)
    foreach(from IN LISTS loops_from_${name})
      list(GET loops_to_${name} ${index} to)
      math(EXPR index "${index} + 1")
      if(op GREATER_EQUAL from AND op LESS_EQUAL to)
        math(EXPR in_loops "${in_loops} + 1")
        break()
      endif()
    endforeach()
  endforeach()
  if(loops_${name})
    set(where "loops: ${in_loops}")
    if(in_loops LESS kMinLoopOps)
      string(APPEND problems " ${in_loops} packed ${reg} ops in its loops (< ${kMinLoopOps});")
    endif()
  else()
    set(where "no loop")
    if(ops LESS kMinBodyOps)
      string(APPEND problems " ${ops} packed ${reg} ops (< ${kMinBodyOps});")
    endif()
  endif()
  set(bad_calls "")
  foreach(call IN LISTS calls_${name})
    string(REGEX REPLACE "\\(.*$" "" callee "${call}")
    if(NOT callee IN_LIST kAllowedCalls)
      list(APPEND bad_calls "${call}")
    endif()
  endforeach()
  list(LENGTH calls_${name} n_calls)
  list(LENGTH bad_calls n_bad)
  math(EXPR n_allowed "${n_calls} - ${n_bad}")
  set(allowed "")
  if(n_allowed GREATER 0)
    set(allowed " (+${n_allowed} allowed)")
  endif()
  if(n_bad GREATER 0)
    list(GET bad_calls 0 first_bad)
    string(APPEND problems " ${n_bad} out-of-line call(s), first: ${first_bad};")
  endif()
  if(problems STREQUAL "")
    set(verdict "ok")
  else()
    set(verdict "FAIL:${problems}")
    math(EXPR failures "${failures} + 1")
  endif()
  string(LENGTH "${name}" len)
  math(EXPR pad "27 - ${len}")
  string(REPEAT " " ${pad} spaces)
  message(STATUS "  ${ISA} ${name}${spaces} packed-ps ${reg}: ${ops} (${where})"
                 "  other:${other}  calls: ${n_bad}${allowed}  ${verdict}")
endforeach()
if(failures GREATER 0)
  message(FATAL_ERROR "check_vectorization: ${failures} ${ISA} kernel(s) failed (see above)")
endif()
