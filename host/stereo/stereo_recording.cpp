#include "stereo/stereo_recording.hpp"

#include <algorithm>

#include "io/stereo_source.hpp"

namespace threefold {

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
  for (const EventReader* reader : source.readers())
    recording.bad_records.push_back(reader->bad_records());
  if (options.width && options.height) {
    recording.width = *options.width;
    recording.height = *options.height;
    recording.size_source = "option";
  } else if (source.width() && source.height()) {
    recording.width = *source.width();
    recording.height = *source.height();
    recording.size_source = "header";
  } else {
    recording.width = max_x + 1;
    recording.height = max_y + 1;
    recording.size_source = "coordinate range";
  }
  return recording;
}

}  // namespace threefold
