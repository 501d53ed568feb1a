# DESIGN 8: dependencies point one way. Each source folder has a layer; a file may include only
# from its own layer or below. Fails listing every upward include (file, the include, both
# layers). Folders not listed (the kernels' headers, tests) are not checked.
set(layers
  "support=0" "io=1" "stereo=2" "sim=2" "render=3" "frontend=3" "estimator=4" "native=5"
  "runtime=5" "report=5"
  "cycle=6" "backends=7" "golden=7" "pocl=7" "model_ir=7" "model_cycle=7"
  "designs=8" "file=8" "runner=8" "sweep=8" "platform=8" "cli=9" "cosim=9")
foreach(entry ${layers})
  string(REPLACE "=" ";" pair "${entry}")
  list(GET pair 0 folder)
  list(GET pair 1 rank)
  set(rank_${folder} ${rank})
endforeach()
file(GLOB_RECURSE sources ${ROOT}/host/*.cpp ${ROOT}/host/*.hpp ${ROOT}/model/*.cpp
     ${ROOT}/model/*.hpp ${ROOT}/model/*.c ${ROOT}/testbench/*.cpp ${ROOT}/testbench/*.hpp)
set(violations "")
foreach(source ${sources})
  file(RELATIVE_PATH relative ${ROOT} ${source})
  string(REGEX MATCH "^[a-z_]+/([a-z_]+)/" match "${relative}")
  set(own "${CMAKE_MATCH_1}")
  if(NOT DEFINED rank_${own})
    continue()
  endif()
  file(STRINGS ${source} lines REGEX "^#include \"")
  foreach(line ${lines})
    string(REGEX MATCH "^#include \"([a-z_]+)/" include_match "${line}")
    set(target "${CMAKE_MATCH_1}")
    if(target AND DEFINED rank_${target})
      if(rank_${target} GREATER rank_${own})
        list(APPEND violations
             "${relative}: ${line} (layer ${own}=${rank_${own}} includes ${target}=${rank_${target}})")
      endif()
    endif()
  endforeach()
endforeach()
if(violations)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "upward includes:\n  ${text}")
endif()
message(STATUS "no upward include")
