#pragma once
// A stereo recording loaded into memory in the canonical merged order, with its sensor size.
#include <filesystem>
#include <string>
#include <vector>

#include "io/read_options.hpp"
#include "io/stream_error.hpp"
#include "stereo/stereo_params.hpp"

namespace threefold {

struct StereoRecording {
  std::vector<Event> events;
  int width = 0, height = 0;
  std::string size_source;                // "option", "header" or "coordinate range"
  std::vector<BadRecordLog> bad_records;  // one per file read
};

// `paths`: one file with a camera column, or LEFT RIGHT. The sensor size comes from the options,
// else the files' headers, else the coordinate range of the events.
StereoRecording load_stereo_recording(const std::vector<std::filesystem::path>& paths,
                                      const ReadOptions& options);

}  // namespace threefold
