# cmake -DHOST=EXE -DAOCX=FILE -DICD=DIR -DREPORT=FILE -P check_channel_depths.cmake
# The channel host program on the model device: the device's report (THREEFOLD_REPORT) must show
# every channel within its declared depth, each carrying the 1000 values the host sent through,
# and the producer's channel full at some point (the model honours the depth: the producer
# outruns the autorun stage and waits for it).
file(REMOVE ${REPORT})
execute_process(COMMAND env OCL_ICD_VENDORS=${ICD} THREEFOLD_DEVICES=model THREEFOLD_QUIET=1
                        THREEFOLD_REPORT=${REPORT} ${HOST} --aocx ${AOCX}
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "host program failed (${status}):\n${out}\n${err}")
endif()
file(READ ${REPORT} report)
string(JSON count LENGTH "${report}" channels)
if(NOT count EQUAL 2)
  message(FATAL_ERROR "expected 2 channels in the report, got ${count}")
endif()
math(EXPR last "${count} - 1")
foreach(i RANGE ${last})
  string(JSON name GET "${report}" channels ${i} name)
  string(JSON depth GET "${report}" channels ${i} depth)
  string(JSON fill GET "${report}" channels ${i} max_fill)
  string(JSON writes GET "${report}" channels ${i} writes)
  message(STATUS "channel ${name}: depth ${depth}, max fill ${fill}, ${writes} writes")
  if(fill GREATER depth OR NOT writes EQUAL 1000)
    message(FATAL_ERROR "channel ${name}: max fill ${fill} of depth ${depth}, ${writes} writes")
  endif()
  if(name STREQUAL "to_twice" AND NOT fill EQUAL depth)
    message(FATAL_ERROR "to_twice never filled (max fill ${fill} of ${depth})")
  endif()
endforeach()
