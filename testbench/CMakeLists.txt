# The three-way testbench: every seed design on golden, pocl and the cycle model over the same
# recordings, through `threefold verify` as a user runs it. Passing means bit-identical outputs
# on every build; on the bundled scene the model must also give the paper's order of display
# rates (simple < combined < channels).
function(threefold_testbench name)
  cmake_parse_arguments(T "" "TIMEOUT;LABELS;PASS" "ARGS" ${ARGN})
  add_test(NAME testbench/${name}
           COMMAND threefold verify --design all --targets golden,pocl,model ${T_ARGS})
  set_tests_properties(testbench/${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
                       FIXTURES_REQUIRED opencl PASS_REGULAR_EXPRESSION "${T_PASS}")
endfunction()

set(identical "verdict: all builds bit-identical")
threefold_testbench(three_way_nstlogo TIMEOUT 300 LABELS "model" PASS "${identical}"
  ARGS --left-camera 1 --sensor 128x128 ${THREEFOLD_STREAMS_DIR}/nstlogo_disp12-8-3.stereo.txt)
threefold_testbench(three_way_moving_persons TIMEOUT 600 LABELS "model" PASS "${identical}"
  ARGS ${THREEFOLD_STREAMS_DIR}/moving_persons.stereo.txt)
threefold_testbench(three_way_bundled_scene TIMEOUT 1200 LABELS "model;slow"
  PASS "holds in the model[^\n]*\n(.|\n)*${identical}"
  ARGS ${THREEFOLD_SCENE_DIR}/left.dat ${THREEFOLD_SCENE_DIR}/right.dat)
