#include "stereo/stereo_recording.hpp"

#include <algorithm>

#include "io/stereo_source.hpp"

namespace threefold {
namespace {

// The options, else the headers, else the coordinate range (computed only when asked for).
template <typename CoordinateRange>
SensorSize choose_size(const ReadOptions& options, const StereoSource& source,
                       CoordinateRange coordinate_range) {
  if (options.width && options.height) return {*options.width, *options.height, "option"};
  if (source.width() && source.height()) return {*source.width(), *source.height(), "header"};
  const auto [max_x, max_y] = coordinate_range();
  return {max_x + 1, max_y + 1, "coordinate range"};
}

}  // namespace

SensorSize stereo_sensor_size(const std::vector<std::filesystem::path>& paths,
                              const ReadOptions& options) {
  auto source = StereoSource::open(paths, options);
  return choose_size(options, source, [&] {
    int max_x = -1, max_y = -1;
    EventChunk chunk;
    while (source.read(chunk)) {
      for (const Event& e : chunk.events) {
        max_x = std::max(max_x, int{e.x});
        max_y = std::max(max_y, int{e.y});
      }
    }
    return std::pair{max_x, max_y};
  });
}

StereoRecording load_stereo_recording(const std::vector<std::filesystem::path>& paths,
                                      const ReadOptions& options) {
  auto source = StereoSource::open(paths, options);
  StereoRecording recording;
  EventChunk chunk;
  int max_x = -1, max_y = -1;
  while (source.read(chunk)) {
    for (const Event& e : chunk.events) {
      max_x = std::max(max_x, int{e.x});
      max_y = std::max(max_y, int{e.y});
    }
    recording.events.insert(recording.events.end(), chunk.events.begin(), chunk.events.end());
  }
  for (const EventReader* reader : source.readers()) recording.reads.push_back(reader->summary());
  const SensorSize size = choose_size(options, source, [&] { return std::pair{max_x, max_y}; });
  recording.width = size.width;
  recording.height = size.height;
  recording.size_source = size.source;
  return recording;
}

}  // namespace threefold
