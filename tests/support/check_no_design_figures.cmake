# The estimator must not know the designs: no kernel, array or parameter name of theirs in
# model/ sources or cost data. The
# paper's Table 1 (model/data/paper_table1.json) is only read by the report that compares.
file(GLOB_RECURSE files "${ROOT}/model/*.cpp" "${ROOT}/model/*.hpp" "${ROOT}/model/data/*.json")
foreach(file IN LISTS files)
  if(file MATCHES "paper_table1.json$")
    continue()
  endif()
  file(READ "${file}" text)
  foreach(name hostpipes combinedAggregator combinedPixelProducer polarityAggregator ca2p rtime rpol IMG_W SCAN_UNROLL)
    string(FIND "${text}" "${name}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${file} mentions '${name}': the estimator must read designs from their IR")
    endif()
  endforeach()
endforeach()
