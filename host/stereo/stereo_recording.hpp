#pragma once
// A stereo recording loaded into memory in the canonical merged order, with its sensor size.
#include <filesystem>
#include <string>
#include <vector>

#include "io/read_options.hpp"
#include "io/read_summary.hpp"
#include "io/stream_error.hpp"
#include "stereo/stereo_params.hpp"

namespace threefold {

struct SensorSize {
  int width = 0, height = 0;
  std::string source;  // as StereoRecording::size_source
};

struct StereoRecording {
  std::vector<Event> events;
  int width = 0, height = 0;
  std::string size_source;         // "option", "header" or "coordinate range"
  std::vector<ReadSummary> reads;  // one per file read
  SensorSize sensor_size() const { return {width, height, size_source}; }
};

// The size load_stereo_recording would choose, without keeping the events: one pass over the
// coordinates, in bounded memory, only when neither the options nor the headers give it.
SensorSize stereo_sensor_size(const std::vector<std::filesystem::path>& paths,
                              const ReadOptions& options);

// `paths`: one file with a camera column, or LEFT RIGHT. The sensor size comes from the options,
// else the files' headers, else the coordinate range of the events.
StereoRecording load_stereo_recording(const std::vector<std::filesystem::path>& paths,
                                      const ReadOptions& options);

}  // namespace threefold
