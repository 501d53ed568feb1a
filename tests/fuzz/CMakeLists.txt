# libFuzzer targets, built only with -DTHREEFOLD_FUZZ=ON and clang (make fuzz; make test builds
# them and runs each for a few seconds): every event reader, the testbench-file reader, the JSON
# data loaders and the SDK front end. Seeds: corpus/<reader>, and the repo's own testbench, kernel
# and data files (scripts/fuzz.sh).
add_custom_target(fuzz_targets)
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
function(fuzz_target name source)
  cmake_parse_arguments(F "" "FORMAT" "LIBS" ${ARGN})
  add_executable(fuzz_${name} ${source})
  if(F_FORMAT)
    target_compile_definitions(fuzz_${name} PRIVATE FUZZ_FORMAT=${F_FORMAT})
  endif()
  target_compile_options(fuzz_${name} PRIVATE ${fuzz_flags})
  target_link_options(fuzz_${name} PRIVATE ${fuzz_flags})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  add_dependencies(fuzz_targets fuzz_${name})
endfunction()
foreach(reader dat evt2 evt3 text csv)
  fuzz_target(${reader} fuzz_reader.cpp FORMAT ${reader} LIBS threefold_io)
endforeach()
fuzz_target(testbench fuzz_testbench.cpp LIBS threefold_testbench_file)
fuzz_target(board fuzz_json_data.cpp FORMAT board LIBS threefold_cycle)
fuzz_target(costs fuzz_json_data.cpp FORMAT costs LIBS threefold_model)
fuzz_target(frontend fuzz_frontend.cpp LIBS threefold_frontend)
