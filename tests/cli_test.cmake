# Runs one command line of a tool and checks how it ends: its exit status, and that its output
# (stdout and stderr together) matches MATCH and not NO_MATCH. ctest's PASS_REGULAR_EXPRESSION
# cannot check a status and an output at once. The command runs in WORKDIR, emptied first, and
# ABSENT (relative to it) must not exist afterwards: what a rejected command line must not
# have written.
#   cmake -DEXIT=<status> -DMATCH=<regex> [-DNO_MATCH=<regex>] [-DABSENT=<path>]
#         -DWORKDIR=<dir> -P cli_test.cmake -- <command> [<argument>...]
set(command)
set(after_separator OFF)
math(EXPR last "${CMAKE_ARGC} - 1")
foreach(i RANGE ${last})
  if(after_separator)
    list(APPEND command "${CMAKE_ARGV${i}}")
  elseif(CMAKE_ARGV${i} STREQUAL "--")
    set(after_separator ON)
  endif()
endforeach()
if(NOT command)
  message(FATAL_ERROR "cli_test.cmake: no command after --")
endif()

file(REMOVE_RECURSE "${WORKDIR}")
file(MAKE_DIRECTORY "${WORKDIR}")
execute_process(COMMAND ${command} WORKING_DIRECTORY "${WORKDIR}" RESULT_VARIABLE status
                OUTPUT_VARIABLE output ERROR_VARIABLE output)
message("${output}")
if(NOT status STREQUAL "${EXIT}")
  message(FATAL_ERROR "exit status '${status}', expected ${EXIT}")
endif()
if(NOT output MATCHES "${MATCH}")
  message(FATAL_ERROR "the output does not match '${MATCH}'")
endif()
if(NO_MATCH AND output MATCHES "${NO_MATCH}")
  message(FATAL_ERROR "the output matches '${NO_MATCH}'")
endif()
if(ABSENT AND EXISTS "${WORKDIR}/${ABSENT}")
  message(FATAL_ERROR "'${ABSENT}' was created")
endif()
