# Runs `threefold info` on the shared recordings and compares its output with a golden file.
# Update the golden with: THREEFOLD_UPDATE_GOLDEN=1 ctest -R cli/info_streams
if(NOT IS_DIRECTORY "${STREAMS}")
  message(STATUS "SKIP: ${STREAMS} is missing")
  return()
endif()
set(runs
  "gen3_640x480.evt2.raw"
  "gen41_1280x720.evt3.raw"
  "ncars_sample.cd.dat"
  "--left-camera|1|nstlogo_disp12-8-3.stereo.txt"
  "--one-based|--sensor|128x128|moving_persons.stereo.txt"
  "--one-based|small_input.stereo.txt")
set(actual "")
foreach(run IN LISTS runs)
  string(REPLACE "|" " " shown "${run}")
  string(REPLACE "|" ";" args "${run}")
  list(POP_BACK args file)
  execute_process(COMMAND "${THREEFOLD}" info ${args} "${STREAMS}/${file}"
                  WORKING_DIRECTORY "${STREAMS}" OUTPUT_VARIABLE out ERROR_VARIABLE err
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "threefold info ${shown} failed (${rc}): ${err}")
  endif()
  string(REPLACE "${STREAMS}/" "" out "${out}")
  string(APPEND actual "$ threefold info ${shown}\n${out}")
endforeach()
if(DEFINED ENV{THREEFOLD_UPDATE_GOLDEN})
  file(WRITE "${GOLDEN}" "${actual}")
  message(STATUS "updated ${GOLDEN}")
  return()
endif()
file(READ "${GOLDEN}" expected)
if(NOT actual STREQUAL expected)
  file(WRITE "${GOLDEN}.actual" "${actual}")
  execute_process(COMMAND diff -u "${GOLDEN}" "${GOLDEN}.actual")
  message(FATAL_ERROR "threefold info differs from ${GOLDEN} (see the diff above; "
                      "THREEFOLD_UPDATE_GOLDEN=1 to accept)")
endif()
