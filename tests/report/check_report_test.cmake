# A report's test: runs the threefold command after `--` in DIR, expects exit status EXPECT and
# the report REPORT written, then opens it in headless Chromium (check_report.mjs with the
# arguments in CHECK, a ;-list) and expects everything asked for drawn, with no console error.
# The screenshot goes to SCREENSHOT.
include(${CMAKE_CURRENT_LIST_DIR}/../support/arguments_after_dashes.cmake)
file(REMOVE "${REPORT}" "${SCREENSHOT}")
execute_process(COMMAND ${after_dashes} WORKING_DIRECTORY "${DIR}" OUTPUT_VARIABLE out
                ERROR_VARIABLE err RESULT_VARIABLE status)
if(NOT "${status}" STREQUAL "${EXPECT}")
  message(FATAL_ERROR "exit status ${status}, expected ${EXPECT}\n${out}${err}")
endif()
if(NOT EXISTS "${REPORT}")
  message(FATAL_ERROR "no report ${REPORT} written\n${out}${err}")
endif()
file(SIZE "${REPORT}" bytes)
execute_process(COMMAND "${NODE}" "${CMAKE_CURRENT_LIST_DIR}/check_report.mjs" "${REPORT}"
                        "${SCREENSHOT}" ${CHECK}
                OUTPUT_VARIABLE check_out ERROR_VARIABLE check_err RESULT_VARIABLE check_status)
message(STATUS "${check_out}report size ${bytes} bytes")
if(NOT "${check_status}" STREQUAL "0")
  message(FATAL_ERROR "the report did not render as expected (status ${check_status}):\n"
                      "${check_out}${check_err}")
endif()
