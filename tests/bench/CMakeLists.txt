add_executable(io_bench io_bench.cpp)
target_link_libraries(io_bench PRIVATE threefold_io benchmark::benchmark threefold_warnings)
target_compile_definitions(io_bench PRIVATE THREEFOLD_STREAMS_DIR="${THREEFOLD_STREAMS_DIR}")
