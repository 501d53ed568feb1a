# The model: clang-15 front end to LLVM IR with HLS-style transforms, and the Stratix V estimator.
find_package(LLVM 15 REQUIRED CONFIG)

add_library(threefold_model STATIC
  frontend/kernel_ir.cpp
  estimator/cost_model.cpp
  estimator/estimate.cpp
  estimator/design_estimate.cpp
  native/native_module.cpp
  cycle/instrument.cpp
)
target_include_directories(threefold_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(threefold_model SYSTEM PUBLIC ${LLVM_INCLUDE_DIRS})
target_compile_definitions(threefold_model PUBLIC ${LLVM_DEFINITIONS_LIST}
                           PRIVATE THREEFOLD_DEFAULT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(threefold_model PUBLIC LLVM fmt::fmt nlohmann_json::nlohmann_json
                      PRIVATE threefold_designs ${CMAKE_DL_LIBS} threefold_warnings)

# The cycle model's runtime: timed kernel modules as SystemC threads on bounded FIFOs.
# Debian's SystemC 2.3.4 is built as C++17; SC_CPLUSPLUS makes its headers agree with it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMC REQUIRED IMPORTED_TARGET systemc)
add_library(threefold_cycle STATIC
  cycle/cycle_sim.cpp
  cycle/timing_table.cpp
  cycle/depth_search.cpp
  cycle/board_profile.cpp
  cycle/wave_recorder.cpp
)
target_include_directories(threefold_cycle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(threefold_cycle PUBLIC SC_CPLUSPLUS=201703L)
target_link_libraries(threefold_cycle PUBLIC threefold_model PkgConfig::SYSTEMC fmt::fmt
                      nlohmann_json::nlohmann_json PRIVATE threefold_warnings)
