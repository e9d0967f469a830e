# Vectorization guard, layer 2: inspects the object code of one ISA's hot loops.
#
#   cmake -DOBJDUMP=<objdump> -DOBJECT=<object file(s)> -DISA=<sse4|avx2|avx512>
#         -DSYMBOLS=<symbol prefix> -DAT_LEAST=<n> -P check_vectorization.cmake
#
# Checks every function of `objdump -d -r -C` of OBJECT whose demangled name starts with
# SYMBOLS (the kernel entry points kdpack::simd::IsaKernels<...>::*, the packet traversal
# void kdpack::simd::traverse_kd_packets<...>) and fails unless
#   0. at least AT_LEAST such functions are there (an inlined or renamed hot loop would
#      otherwise escape the check);
#   1. it contains packed single-precision arithmetic (add/sub/mul/div/min/max/sqrt/rcp/rsqrt,
#      FMA forms) on registers of the ISA's width (xmm for sse4, ymm for avx2, zmm for avx512):
#      at least kMinLoopOps of them inside its loops for functions that loop over a span of
#      triangles, blocks or nodes (a std::span parameter), at least kMinBodyOps in the body of
#      the others (box, sphere);
#   2. it transfers control to no other function: no `call` (direct or indirect) and no tail
#      `jmp` out of the function, except to the names in kAllowedCalls.
# "Its loops" are the address ranges spanned by its backward branches, which is where GCC and
# Clang place a loop body whatever the block order. The body includes the function's
# `[clone .cold]` part (unlikely paths moved to .text.unlikely).
# Prints one summary line per function; exits with an error if any function fails.
cmake_minimum_required(VERSION 3.25)

# Floors well below what the hot loops contain (with GCC 12 and Clang 14 at -O1..-O3: 23
# packed operations in each triangle loop, 15-27 in the box, 37-42 in the sphere; FMA
# contraction would merge about 9 of the 23): low enough that instruction selection,
# contraction or unrolling choices cannot trip them, high enough that a loop whose triangle
# test fell back to scalar code fails even when the packet set-up around it (3 packed
# divisions) did not.
set(kMinLoopOps 8)
set(kMinBodyOps 4)
# __stack_chk_fail: hardened toolchains (e.g. Ubuntu's default -fstack-protector-strong) call
# it on the failing exit path of functions with stack arrays; it is never in a loop.
set(kAllowedCalls __stack_chk_fail)

foreach(var OBJDUMP OBJECT ISA SYMBOLS AT_LEAST)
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
# SYMBOLS as a regular expression matched at the start of a demangled name.
string(REGEX REPLACE "([][+.*()^$?|\\])" "\\\\\\1" symbols_re "${SYMBOLS}")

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

# Functions are numbered f0, f1, ... in the order found; `names` holds their demangled names.
set(names "")
set(current "") # the function whose body is being read ("" outside the checked ones)
set(last_branch "")
foreach(line IN LISTS dump)
  if(line MATCHES "^[0-9a-f]+ <(.*)>:$")
    # A symbol: one of the checked functions (or its cold part), or some other function.
    set(symbol "${CMAKE_MATCH_1}")
    set(current "")
    set(cold FALSE)
    if(symbol MATCHES "^(.*) \\(clone \\.cold\\)$")
      set(symbol "${CMAKE_MATCH_1}")
      set(cold TRUE)
    endif()
    string(FIND "${symbol}" "${SYMBOLS}" at)
    if(at EQUAL 0)
      list(FIND names "${symbol}" id)
      if(id EQUAL -1)
        list(LENGTH names id)
        list(APPEND names "${symbol}")
        foreach(class xmm ymm zmm)
          set(count_f${id}_${class} 0)
        endforeach()
      endif()
      set(current f${id})
      set(base_${current} "${symbol}")
      if(NOT cold)
        set(found_${current} TRUE)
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
      if(operands MATCHES "^[0-9a-f]+ <(.*)>$")
        string(FIND "${CMAKE_MATCH_1}" "${base_${current}}" at)
        if(NOT at EQUAL 0)
          list(APPEND calls_${current} "${operands}")
        endif()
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
      # A relocation against a section (a local function: .text+offset) says less than the
      # name objdump printed with the call; keep that one.
      if(NOT target MATCHES "^\\.")
        list(POP_BACK calls_${current})
        list(APPEND calls_${current} "${target}")
      endif()
    elseif(target MATCHES "^\\.text\\.unlikely" OR target STREQUAL "${base_${current}} (clone .cold)")
      # A jump into the function's own cold part: not a call.
    else()
      list(APPEND calls_${current} "${target}")
    endif()
    set(last_branch "")
  endif()
endforeach()

set(failures 0)
list(LENGTH names found)
message(STATUS "vectorization check of ${ISA} (${reg}) in ${OBJECT}: ${found} function(s) "
               "named ${SYMBOLS}...")
if(found LESS AT_LEAST)
  message(STATUS "  FAIL: ${found} function(s) found, at least ${AT_LEAST} expected: a hot loop "
                 "was inlined into a caller or renamed, so this check no longer sees it")
  math(EXPR failures "${failures} + 1")
endif()
set(index 0)
foreach(name IN LISTS names)
  set(f f${index})
  math(EXPR index "${index} + 1")
  set(problems "")
  if(NOT found_${f})
    string(APPEND problems " only a cold part found;")
  endif()
  set(ops ${count_${f}_${reg}})
  set(other "")
  foreach(class xmm ymm zmm)
    if(NOT class STREQUAL reg AND count_${f}_${class})
      string(APPEND other " ${class}:${count_${f}_${class}}")
    endif()
  endforeach()
  # Packed operations of the right width inside the loop ranges.
  set(in_loops 0)
  foreach(op IN LISTS ops_${f})
    set(loop 0)
    foreach(from IN LISTS loops_from_${f})
      list(GET loops_to_${f} ${loop} to)
      math(EXPR loop "${loop} + 1")
      if(op GREATER_EQUAL from AND op LESS_EQUAL to)
        math(EXPR in_loops "${in_loops} + 1")
        break()
      endif()
    endforeach()
  endforeach()
  string(FIND "${name}" "std::span" takes_span)
  if(NOT takes_span EQUAL -1)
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
  foreach(call IN LISTS calls_${f})
    string(REGEX REPLACE "\\(.*$" "" callee "${call}")
    if(NOT callee IN_LIST kAllowedCalls)
      list(APPEND bad_calls "${call}")
    endif()
  endforeach()
  list(LENGTH calls_${f} n_calls)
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
  # The name without its parameter list, for the log.
  string(REGEX REPLACE "\\((kdpack|std|unsigned|float|int|bool|const|xsimd)[^<]*$" "" short "${name}")
  string(REGEX REPLACE "\\(std::span.*$" "" short "${short}")
  message(STATUS "  ${short}: packed-ps ${reg}: ${ops} (${where})  other:${other}"
                 "  calls: ${n_bad}${allowed}  ${verdict}")
endforeach()
if(failures GREATER 0)
  message(FATAL_ERROR "check_vectorization: ${failures} ${ISA} check(s) failed (see above)")
endif()
