# Runs the command after `--` in DIR (default: here), expects exit status EXPECT and, when GOLDEN
# is given, compares what it printed (stdout, then stderr) with that golden file; when ABSENT is
# given, that file must not exist afterwards.
# Update a golden with: THREEFOLD_UPDATE_GOLDEN=1 ctest -R <test>
include(${CMAKE_CURRENT_LIST_DIR}/arguments_after_dashes.cmake)
set(command ${after_dashes})
if(NOT DIR)
  set(DIR ".")
endif()
if(ABSENT)
  file(REMOVE "${ABSENT}")
endif()
execute_process(COMMAND ${command} WORKING_DIRECTORY "${DIR}" OUTPUT_VARIABLE out
                ERROR_VARIABLE err RESULT_VARIABLE status)
# Under AddressSanitizer (make test-sanitize) a command whose NDRange work-items switch contexts
# prints ASan's one-time note about swapcontext; it is not the command's output. A real report
# still fails the test by its exit status (86).
string(REGEX REPLACE "==[0-9]+==WARNING: ASan doesn't fully support makecontext/swapcontext[^\n]*\n"
       "" err "${err}")
# ABSENT: a file the command must not leave behind (a failed command's partial output).
if(ABSENT AND EXISTS "${ABSENT}")
  message(FATAL_ERROR "${ABSENT} exists after the command: a failed command left its output")
endif()
list(POP_FRONT command program)
get_filename_component(program "${program}" NAME)
string(REPLACE ";" " " shown "${program} ${command}")
set(actual "$ ${shown}\n${out}${err}exit status ${status}\n")
# Paths under the build folder print as BUILD/..., and under the working folder (the source
# tree) relative to it, as on any machine and in any build folder.
if(BUILD_DIR)
  string(REPLACE "${BUILD_DIR}/" "BUILD/" actual "${actual}")
endif()
get_filename_component(absolute_dir "${DIR}" ABSOLUTE)
string(REPLACE "${absolute_dir}/" "" actual "${actual}")
if(NOT GOLDEN)
  if(NOT "${status}" STREQUAL "${EXPECT}")
    message(FATAL_ERROR "exit status ${status}, expected ${EXPECT}: ${shown}\n${out}${err}")
  endif()
  return()
endif()
if(DEFINED ENV{THREEFOLD_UPDATE_GOLDEN})
  file(WRITE "${GOLDEN}" "${actual}")
  message(STATUS "updated ${GOLDEN}")
  return()
endif()
if(NOT "${status}" STREQUAL "${EXPECT}")
  message(FATAL_ERROR "exit status ${status}, expected ${EXPECT}: ${shown}\n${out}${err}")
endif()
file(READ "${GOLDEN}" expected)
if(NOT actual STREQUAL expected)
  file(WRITE "${GOLDEN}.actual" "${actual}")
  execute_process(COMMAND diff -u "${GOLDEN}" "${GOLDEN}.actual")
  message(FATAL_ERROR "the output differs from ${GOLDEN} (see the diff above; "
                      "THREEFOLD_UPDATE_GOLDEN=1 to accept)")
endif()
