# Event-stream I/O: the library every other part of threefold reads and writes events with.
add_library(threefold_io STATIC
  io/byte_source.cpp
  io/dat_reader.cpp
  io/event_reader.cpp
  io/event_writer.cpp
  io/evt2_reader.cpp
  io/evt3_reader.cpp
  io/open_reader.cpp
  io/percent_header.cpp
  io/stereo_source.cpp
  io/stream_error.cpp
  io/stream_format.cpp
  io/stream_stats.cpp
  io/text_reader.cpp
)
target_include_directories(threefold_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(threefold_io PUBLIC fmt::fmt PRIVATE threefold_warnings)

add_executable(threefold
  cli/main.cpp
  cli/cli_support.cpp
  cli/convert_command.cpp
  cli/info_command.cpp
)
target_link_libraries(threefold PRIVATE threefold_io CLI11::CLI11 nlohmann_json::nlohmann_json
                                        threefold_warnings)
set_target_properties(threefold PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
