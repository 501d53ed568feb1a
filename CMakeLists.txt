cmake_minimum_required(VERSION 3.25)
project(threefold VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(THREEFOLD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

# Warnings for our own targets only; never edit global CMAKE_CXX_FLAGS.
add_library(threefold_warnings INTERFACE)
target_compile_options(threefold_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                    -Wno-sign-conversion)

find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PNG REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(OpenCL REQUIRED)

set(THREEFOLD_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder beside the checkout")
set(THREEFOLD_STREAMS_DIR "${THREEFOLD_SHARED_DIR}/streams")

add_subdirectory(host)
add_subdirectory(model)
enable_testing()
add_subdirectory(tests)
add_subdirectory(testbench)
