// Writes a long stereo recording for the huge-stream benchmark: a recording (LEFT RIGHT) played
// end to end until at least EVENTS events, each copy later by the recording's span, as a CD-layout
// DAT pair in OUT_DIR. Streams in both directions: memory is one copy of the recording.
#include <fmt/format.h>

#include <cstdlib>
#include <exception>
#include <filesystem>

#include "io/event_writer.hpp"
#include "stereo/stereo_recording.hpp"

int main(int argc, char** argv) {
  using namespace threefold;
  if (argc != 5) {
    fmt::print(stderr, "usage: tile_recording LEFT RIGHT EVENTS OUT_DIR\n");
    return 2;
  }
  try {
    const StereoRecording recording = load_stereo_recording({argv[1], argv[2]}, {});
    if (recording.events.empty()) throw std::runtime_error("the recording holds no events");
    const uint64_t wanted = std::strtoull(argv[3], nullptr, 10);
    const std::filesystem::path out_dir = argv[4];
    std::filesystem::create_directories(out_dir);
    WriteOptions options;
    options.width = recording.width;
    options.height = recording.height;
    auto left = open_writer(out_dir / "left.dat", StreamFormat::dat_cd, options);
    auto right = open_writer(out_dir / "right.dat", StreamFormat::dat_cd, options);
    const int64_t span_us = recording.events.back().t_us + 1;
    std::vector<Event> left_copy, right_copy;
    uint64_t written = 0, copies = 0;
    while (written < wanted) {
      left_copy.clear();
      right_copy.clear();
      for (Event e : recording.events) {
        e.t_us += int64_t(copies) * span_us;
        (e.camera == Camera::left ? left_copy : right_copy).push_back(e);
      }
      left->write(left_copy);
      right->write(right_copy);
      written += recording.events.size();
      ++copies;
    }
    left->finish();
    right->finish();
    fmt::print("{}: {} events ({} copies of {} events, {:.1f} s)\n", out_dir.string(), written,
               copies, recording.events.size(), double(copies) * double(span_us) / 1e6);
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "tile_recording: {}\n", e.what());
    return 1;
  }
}
