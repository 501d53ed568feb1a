# Issue 16: no shell between threefold and the tools it runs. Runs threefold with every path it
# hands to a tool inside a folder whose name holds spaces, single and double quotes, `$(...)`, a
# backtick command and a non-ASCII letter, the build cache (llc-15, gcc, g++) and the temporary
# folder (clang-15's output) there too:
#   run --design channels --target golden       the golden C++ build (g++)
#   run --design channels --target model --waves  clang-15, llc-15, gcc, vcd2fst
#   verify --testbench                          a testbench and kernel file copied there (the
#                                               front end, llc-15, gcc on golden, ir, the model)
# Each must exit 0, the waveform must exist, and no file named pwned may appear (a shell would
# have run `touch pwned` from the folder's name, in threefold's working folder or beside it).
# -DTHREEFOLD=program -DROOT=source folder -DSTREAM=stereo text file -DWORK=a scratch folder
# One single quote before `$(...)`: a command that wraps the path in '...' leaves the rest of the
# name unquoted, and a shell would run both commands in it.
set(hostile "${WORK}/it's \"odd\" $(touch pwned) `touch pwned` é")
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/cwd" "${hostile}/tmp")
set(ENV{THREEFOLD_CACHE_DIR} "${hostile}/cache")
set(ENV{TMPDIR} "${hostile}/tmp")
file(COPY "${ROOT}/tests/kernels/sdk/ii_two.cl" DESTINATION "${hostile}")
file(READ "${ROOT}/tests/testbenches/ii_two.yaml" testbench)
string(REPLACE "../kernels/sdk/ii_two.cl" "ii_two.cl" testbench "${testbench}")
file(WRITE "${hostile}/ii_two.yaml" "${testbench}")

set(failures "")
function(run_threefold)
  execute_process(COMMAND "${THREEFOLD}" ${ARGN} WORKING_DIRECTORY "${WORK}/cwd"
                  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE status)
  string(REPLACE ";" " " shown "threefold ${ARGN}")
  message(STATUS "$ ${shown}: exit status ${status}")
  if(NOT status STREQUAL "0")
    set(failures "${failures}\n$ ${shown}\nexit status ${status}\n${out}${err}" PARENT_SCOPE)
  endif()
endfunction()

set(stream --left-camera 1 --sensor 128x128 "${STREAM}")
run_threefold(run --design channels --target golden ${stream})
run_threefold(run --design channels --target model --waves "${hostile}/w.fst" ${stream})
run_threefold(verify --testbench "${hostile}/ii_two.yaml" --targets golden,ir,model --timeout 30)

if(NOT EXISTS "${hostile}/w.fst")
  string(APPEND failures "\nno waveform ${hostile}/w.fst")
endif()
file(GLOB_RECURSE pwned LIST_DIRECTORIES true "${WORK}/*pwned")
foreach(path IN LISTS pwned)
  get_filename_component(name "${path}" NAME)
  if(name STREQUAL "pwned")
    string(APPEND failures "\na shell ran a command from the folder's name: ${path} exists")
  endif()
endforeach()
if(EXISTS "${WORK}/pwned" OR EXISTS "${WORK}/cwd/pwned" OR EXISTS "${hostile}/pwned")
  string(APPEND failures "\na shell ran a command from the folder's name: pwned exists")
endif()
if(failures)
  message(FATAL_ERROR "paths with shell syntax:${failures}")
endif()
file(REMOVE_RECURSE "${WORK}")
