# The model: clang-15 front end to LLVM IR with HLS-style transforms, and the Stratix V estimator.
find_package(LLVM 15 REQUIRED CONFIG)

add_library(threefold_model STATIC
  frontend/kernel_ir.cpp
  estimator/cost_model.cpp
  estimator/estimate.cpp
  estimator/design_estimate.cpp
  native/native_module.cpp
)
target_include_directories(threefold_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(threefold_model SYSTEM PUBLIC ${LLVM_INCLUDE_DIRS})
target_compile_definitions(threefold_model PUBLIC ${LLVM_DEFINITIONS_LIST}
                           PRIVATE THREEFOLD_DEFAULT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(threefold_model PUBLIC LLVM fmt::fmt nlohmann_json::nlohmann_json
                      PRIVATE threefold_designs ${CMAKE_DL_LIBS} threefold_warnings)
