# `threefold run --design DESIGN --target TARGET INPUTS -o OUT/DESIGN_TARGET` must write the same
# bytes (OUT.bin and OUT.csv) as `threefold run --design software`: the runs stream their input
# and write as they go, so this checks the streamed path of a design against the reference.
# Arguments: -DTHREEFOLD=path -DDESIGN= -DTARGET= -DOUT=folder, the inputs after `--`.
include(${CMAKE_CURRENT_LIST_DIR}/arguments_after_dashes.cmake)
set(inputs ${after_dashes})
set(reference "${OUT}/software_for_${DESIGN}_${TARGET}")  # one per test: they run in parallel
set(design "${OUT}/${DESIGN}_${TARGET}")
foreach(run "software;${reference}" "${DESIGN};${design}")
  list(GET run 0 run_design)
  list(GET run 1 run_out)
  file(REMOVE "${run_out}.bin" "${run_out}.csv")
  execute_process(COMMAND "${THREEFOLD}" run --design ${run_design} --target ${TARGET} ${inputs}
                          -o "${run_out}"
                  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "run --design ${run_design} --target ${TARGET}: exit status ${status}\n${out}${err}")
  endif()
endforeach()
foreach(suffix bin csv)
  file(SHA256 "${reference}.${suffix}" want)
  file(SHA256 "${design}.${suffix}" got)
  if(NOT want STREQUAL got)
    message(FATAL_ERROR "${design}.${suffix} differs from ${reference}.${suffix}")
  endif()
endforeach()
message(STATUS "${DESIGN} on ${TARGET}: OUT.bin and OUT.csv identical to the software reference's")
