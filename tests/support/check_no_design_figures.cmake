# The estimator and the builds behind the launch seam must not know the designs: no kernel,
# array or parameter name of theirs in model/ sources or cost data, nor in the backends (golden,
# pocl, ir, cycle model), which launch any kernel by name. The paper's Table 1
# (model/data/paper_table1.json) is only read by the report that compares.
file(GLOB_RECURSE files "${ROOT}/model/*.cpp" "${ROOT}/model/*.hpp" "${ROOT}/model/data/*.json")
foreach(folder backends golden pocl model_ir model_cycle)
  file(GLOB_RECURSE backend_files "${ROOT}/host/${folder}/*.cpp" "${ROOT}/host/${folder}/*.hpp")
  list(APPEND files ${backend_files})
endforeach()
foreach(file IN LISTS files)
  if(file MATCHES "paper_table1.json$")
    continue()
  endif()
  file(READ "${file}" text)
  foreach(name hostpipes combinedAggregator combinedPixelProducer polarityAggregator ca2p CA2P rtime rpol IMG_W SCAN_UNROLL "Design::")
    string(FIND "${text}" "${name}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${file} mentions '${name}': the estimator reads designs from their IR, the builds launch kernels by name")
    endif()
  endforeach()
endforeach()
