add_executable(io_bench io_bench.cpp)
target_link_libraries(io_bench PRIVATE threefold_io benchmark::benchmark threefold_warnings)
target_compile_definitions(io_bench PRIVATE THREEFOLD_STREAMS_DIR="${THREEFOLD_STREAMS_DIR}")

add_executable(reference_bench reference_bench.cpp)
target_link_libraries(reference_bench PRIVATE threefold_stereo benchmark::benchmark threefold_warnings)
target_compile_definitions(reference_bench PRIVATE THREEFOLD_SCENE_DIR="${THREEFOLD_SCENE_DIR}")
add_dependencies(reference_bench bundled_scene)

# Long recordings for the huge-stream benchmark (scripts/bench.sh).
add_executable(tile_recording tile_recording.cpp)
target_link_libraries(tile_recording PRIVATE threefold_stereo threefold_warnings)
