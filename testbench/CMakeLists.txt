cmake_language(DEFER CALL threefold_scale_test_timeouts)
# Testbench files (DESIGN 7): YAML files that drive users' kernels without C++ (file/).
find_package(yaml-cpp REQUIRED)
add_library(threefold_testbench_file STATIC file/testbench_file.cpp file/section_reader.cpp
            file/buffer_section.cpp file/buffer_fill.cpp file/element_type.cpp
            file/program_check.cpp)
target_include_directories(threefold_testbench_file PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(threefold_testbench_file PUBLIC threefold_io threefold_frontend fmt::fmt
                      PRIVATE yaml-cpp threefold_warnings)

# A testbench file's host program through the launch seam, on any backend.
add_library(threefold_testbench_runner STATIC runner/testbench_depths.cpp runner/testbench_run.cpp
            runner/verdict.cpp)
target_link_libraries(threefold_testbench_runner PUBLIC threefold_testbench_file threefold_sdk_backends
                      PRIVATE threefold_warnings)

# Design-space sweeps (sweep files: points estimated and run on the cycle model, locally or as a
# Slurm job array).
add_library(threefold_sweep_file STATIC sweep/sweep_file.cpp)
target_link_libraries(threefold_sweep_file PUBLIC threefold_testbench_file threefold_designs
                      PRIVATE yaml-cpp threefold_warnings)
add_library(threefold_sweep STATIC sweep/sweep_point.cpp sweep/sweep_results.cpp
            sweep/slurm_array.cpp)
target_link_libraries(threefold_sweep PUBLIC threefold_sweep_file threefold_runner
                      nlohmann_json::nlohmann_json PRIVATE threefold_warnings)

# The three-way testbench: every seed design on golden, pocl and the cycle model over the same
# recordings, through `threefold verify` as a user runs it. Passing is its exit status 0: every
# build bit-identical (3 on a difference); on the bundled scene --expect-paper-order also needs
# the model's display rates in the paper's order (simple < combined < channels; exit 6).
function(threefold_testbench name)
  cmake_parse_arguments(T "" "TIMEOUT" "LABELS;ARGS" ${ARGN})
  add_test(NAME testbench/${name}
           COMMAND threefold verify --design all --targets golden,pocl,model ${T_ARGS})
  set_tests_properties(testbench/${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
                       FIXTURES_REQUIRED opencl)
endfunction()

threefold_testbench(three_way_nstlogo TIMEOUT 300 LABELS "model"
  ARGS --left-camera 1 --sensor 128x128 ${THREEFOLD_STREAMS_DIR}/nstlogo_disp12-8-3.stereo.txt)
threefold_testbench(three_way_moving_persons TIMEOUT 600 LABELS "model"
  ARGS ${THREEFOLD_STREAMS_DIR}/moving_persons.stereo.txt)
threefold_testbench(three_way_bundled_scene TIMEOUT 1200 LABELS "model;slow"
  ARGS --expect-paper-order ${THREEFOLD_SCENE_DIR}/left.dat ${THREEFOLD_SCENE_DIR}/right.dat)

# RTL co-simulation (DESIGN 4.4): rtl/ verilated into SystemC modules, driven by the cycle model.
find_package(verilator REQUIRED HINTS $ENV{VERILATOR_ROOT})

# One verilated level producer per sensor size the co-simulation runs (its frames are sized at
# verilation time, as the kernel's are at compile time).
function(threefold_cosim_rtl target width height)
  verilate(${target} SYSTEMC TRACE_FST PREFIX Vlevel_producer_${width}x${height}
           SOURCES ${CMAKE_SOURCE_DIR}/rtl/level_producer.sv
           VERILATOR_ARGS -Wall -GIMG_W=${width} -GIMG_H=${height})
endfunction()

add_executable(threefold-cosim cosim/cosim_main.cpp cosim/level_producer_cosim.cpp cosim/rtl_area.cpp)
target_include_directories(threefold-cosim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Verilator's own headers are not ours to warn about.
target_include_directories(threefold-cosim SYSTEM PRIVATE ${VERILATOR_ROOT}/include
                           ${VERILATOR_ROOT}/include/vltstd)
target_link_libraries(threefold-cosim PRIVATE threefold_cli threefold_runner threefold_cycle)
set_source_files_properties(cosim/cosim_main.cpp cosim/level_producer_cosim.cpp cosim/rtl_area.cpp
                            PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Wpedantic")
set_target_properties(threefold-cosim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
threefold_cosim_rtl(threefold-cosim 320 240)
threefold_cosim_rtl(threefold-cosim 128 128)

# The RTL's unit testbenches (Verilator's C++ models: no SystemC, many in one process).
add_executable(rtl_tests rtl_tests/rtl_testbench_test.cpp)
target_include_directories(rtl_tests SYSTEM PRIVATE ${VERILATOR_ROOT}/include
                           ${VERILATOR_ROOT}/include/vltstd)
target_link_libraries(rtl_tests PRIVATE GTest::gtest_main)
set_source_files_properties(rtl_tests/rtl_testbench_test.cpp
                            PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Wpedantic")
verilate(rtl_tests TRACE_FST PREFIX Vchannel_fifo_d4 SOURCES ${CMAKE_SOURCE_DIR}/rtl/channel_fifo.sv
         VERILATOR_ARGS -Wall -GWIDTH=32 -GDEPTH=4)
verilate(rtl_tests TRACE_FST PREFIX Vchannel_fifo_d1 SOURCES ${CMAKE_SOURCE_DIR}/rtl/channel_fifo.sv
         VERILATOR_ARGS -Wall -GWIDTH=32 -GDEPTH=1)
verilate(rtl_tests TRACE_FST PREFIX Vlevel_producer_8x4 SOURCES ${CMAKE_SOURCE_DIR}/rtl/level_producer.sv
         VERILATOR_ARGS -Wall -GIMG_W=8 -GIMG_H=4)
math(EXPR rtl_timeout_s "120 * ${THREEFOLD_TIMEOUT_SCALE}")
math(EXPR rtl_discovery_timeout_s "30 * ${THREEFOLD_TIMEOUT_SCALE}")
gtest_discover_tests(rtl_tests TEST_PREFIX "cosim/" DISCOVERY_TIMEOUT ${rtl_discovery_timeout_s}
                     NO_PRETTY_VALUES PROPERTIES LABELS cosim TIMEOUT ${rtl_timeout_s})

# Co-simulation runs (label cosim), each its own process: one SystemC elaboration per process.
# threefold_cosim_test(NAME TIMEOUT T STATUS S ARGS ...): threefold-cosim exits with status S
# (0 identical and within tolerance, 3 events differ, 4 cycles differ).
function(threefold_cosim_test name)
  cmake_parse_arguments(T "" "TIMEOUT;STATUS" "ARGS" ${ARGN})
  add_test(NAME cosim/${name}
           COMMAND ${CMAKE_COMMAND} -DEXPECT=${T_STATUS}
                   -P ${CMAKE_SOURCE_DIR}/tests/support/check_command_golden.cmake
                   -- $<TARGET_FILE:threefold-cosim> ${T_ARGS})
  set_tests_properties(cosim/${name} PROPERTIES LABELS cosim TIMEOUT ${T_TIMEOUT})
endfunction()
# Label heavy: the bundled scene co-simulated, minutes each under the sanitizers. CI's sanitizer
# pass leaves heavy and slow out; make test-sanitize runs everything.

threefold_cosim_test(level_producer_nstlogo TIMEOUT 120 STATUS 0
  ARGS --no-model --left-camera 1 --sensor 128x128 ${THREEFOLD_STREAMS_DIR}/nstlogo_disp12-8-3.stereo.txt)
threefold_cosim_test(level_producer_bundled_scene TIMEOUT 300 STATUS 0
  ARGS --no-model ${THREEFOLD_SCENE_DIR}/left.dat ${THREEFOLD_SCENE_DIR}/right.dat)
# At the II the estimator gives the kernel's loop, the RTL's cycles must match the model's.
threefold_cosim_test(level_producer_cycles_match_the_model_at_the_kernels_ii TIMEOUT 300 STATUS 0
  ARGS --rtl-ii 4 ${THREEFOLD_SCENE_DIR}/left.dat ${THREEFOLD_SCENE_DIR}/right.dat)
set_property(TEST cosim/level_producer_bundled_scene
                  cosim/level_producer_cycles_match_the_model_at_the_kernels_ii
             APPEND PROPERTY LABELS heavy)
# On nstlogo the RTL's cycles are 0.938 of the model's: within 10%, beyond a 1% tolerance,
# which exits 4.
threefold_cosim_test(level_producer_cycles_beyond_tolerance TIMEOUT 300 STATUS 4
  ARGS --tolerance 0.01 --left-camera 1 --sensor 128x128 ${THREEFOLD_STREAMS_DIR}/nstlogo_disp12-8-3.stereo.txt)
threefold_cosim_test(area_yosys_beside_the_estimator TIMEOUT 300 STATUS 0 ARGS --area)
add_dependencies(threefold-cosim bundled_scene)

# Every RTL file lint-clean under verilator -Wall, at the parameters the builds use.
function(threefold_rtl_lint name file)
  add_test(NAME cosim/lint_${name} COMMAND verilator --lint-only -Wall ${ARGN} ${CMAKE_SOURCE_DIR}/rtl/${file})
  set_tests_properties(cosim/lint_${name} PROPERTIES LABELS cosim TIMEOUT 60)
endfunction()
threefold_rtl_lint(channel_fifo channel_fifo.sv)
threefold_rtl_lint(channel_fifo_depth1 channel_fifo.sv -GDEPTH=1)
threefold_rtl_lint(level_producer level_producer.sv)
threefold_rtl_lint(level_producer_128x128 level_producer.sv -GIMG_W=128 -GIMG_H=128)

# Sweep files with the build's folders in them (the bundled scene, the shared streams).
foreach(sweep streaming_scene streaming_demo streaming_nstlogo)
  configure_file(sweeps/${sweep}.yaml.in ${CMAKE_BINARY_DIR}/sweeps/${sweep}.yaml @ONLY)
endforeach()
