# HTML reports opened in a real browser (Debian's chromium, headless, driven by playwright-core):
# no console error, every chart drawn by Chart.js, the channel graph drawn, each section there.
# Screenshots are kept in BUILD/report-screenshots/.
find_program(THREEFOLD_NODE node REQUIRED)
set(report_dir ${CMAKE_BINARY_DIR}/report-screenshots)
file(MAKE_DIRECTORY ${report_dir})
set(nstlogo ${THREEFOLD_STREAMS_DIR}/nstlogo_disp12-8-3.stereo.txt --sensor 128x128 --left-camera 1)

# report_test(NAME STATUS CHECK-ARGS -- THREEFOLD-ARGS...): the command writes report NAME.html.
function(report_test name status check)
  set(report ${report_dir}/${name}.html)
  add_test(NAME report/${name}
           COMMAND ${CMAKE_COMMAND} -DEXPECT=${status} -DDIR=${CMAKE_SOURCE_DIR}
                   -DREPORT=${report} -DSCREENSHOT=${report_dir}/${name}.png
                   -DNODE=${THREEFOLD_NODE} "-DCHECK=${check}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_report_test.cmake
                   -- $<TARGET_FILE:threefold> ${ARGN} --report ${report})
  set_tests_properties(report/${name} PROPERTIES LABELS "unit;browser" TIMEOUT 180)
endfunction()

report_test(estimate_seed_designs 0
  "--sections;summary,resources,loops,channels,source;--graphs;4"
  estimate --design all)
report_test(estimate_kernel_file 0
  "--sections;summary,resources,loops,channels,source;--graphs;1"
  estimate tests/kernels/sdk/vector_channels.cl)
report_test(run_channels_model 0
  "--sections;summary,resources,loops,channels,timing-0,source;--graphs;1;--min-charts;6"
  run --design channels --target model ${nstlogo})
# The CPU reference has no kernels: a report of what it did, still written.
report_test(run_software_reference 0 "--sections;summary" run --design software ${nstlogo})
# Frames of threefold render to show in the verify report.
add_test(NAME report/render_frames_to_show
         COMMAND $<TARGET_FILE:threefold> render tests/data/cli/eval_disparities_whole.csv
                 --every 500us -o ${report_dir}/frames
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(report/render_frames_to_show PROPERTIES LABELS unit FIXTURES_SETUP report_frames)
report_test(verify_seed_designs 0
  "--sections;summary,designs,resources,channels,timing-0,timing-3,images,source;--graphs;4;--min-charts;12;--images;2"
  verify --design all --targets golden,model ${nstlogo}
  --report-image ${report_dir}/frames/disparity_000000.png
  --report-image ${report_dir}/frames/disparity_000001.png)
set_tests_properties(report/verify_seed_designs PROPERTIES FIXTURES_REQUIRED report_frames)
report_test(depths_channels 0
  "--sections;summary,depths,channels,timing-0;--graphs;1;--min-charts;5"
  depths --design channels --limit-events 20000 --max-depth 64
  ${CMAKE_BINARY_DIR}/scene/left.dat ${CMAKE_BINARY_DIR}/scene/right.dat)
# A testbench on three builds: the model's kernel activity and channel occupancy charted.
report_test(testbench_compute_units 0
  "--sections;summary,timing-0,channels,source;--graphs;1;--min-charts;3"
  verify --testbench tests/testbenches/compute_units.yaml)
# A run that ends in a deadlock still writes its report, with the wait-for cycle drawn in red.
report_test(testbench_deadlock 4
  "--sections;summary,deadlock,channels,source;--graphs;1;--wait-for-edges;2"
  verify --testbench tests/testbenches/autorun_deadlock.yaml --targets model)
# A sweep: the Pareto plot and the table of points, the design's estimate at the chosen point.
report_test(sweep_nstlogo 0
  "--sections;summary,resources,channels,sweep,source;--graphs;1;--min-charts;1"
  sweep ${CMAKE_BINARY_DIR}/sweeps/streaming_nstlogo.yaml -o ${CMAKE_CURRENT_BINARY_DIR}/sweep_report -j 2)
