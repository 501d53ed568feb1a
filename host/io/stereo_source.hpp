#pragma once
// Stereo input in the canonical merged order (DESIGN 2.1): a left and a right file, or one file
// with a camera column. Streams in chunks; memory stays bounded by the chunk size unless one
// camera runs far ahead of the other inside a single camera-column file.
#include <array>
#include <filesystem>
#include <memory>

#include "io/event_reader.hpp"

namespace threefold {

class StereoSource {
 public:
  static StereoSource open_pair(const std::filesystem::path& left,
                                const std::filesystem::path& right, const ReadOptions& options);
  // Throws StreamError if the file has no camera column.
  static StereoSource open_single(const std::filesystem::path& path, const ReadOptions& options);
  // The same from a reader already open (which must have a camera column).
  static StereoSource from_single(std::unique_ptr<EventReader> reader);
  // One path: a camera-column file; two: left and right.
  static StereoSource open(const std::vector<std::filesystem::path>& paths,
                           const ReadOptions& options);

  bool read(EventChunk& chunk, size_t max_events = EventReader::default_chunk_events);
  bool has_ground_truth() const { return has_ground_truth_; }
  // The readers behind the stream: one (camera-column file) or two (left, right).
  std::vector<const EventReader*> readers() const;
  std::optional<int> width() const;
  std::optional<int> height() const;

 private:
  struct Pending {
    std::vector<Event> events;
    std::vector<float> ground_truth;
    size_t head = 0;
    bool exhausted = false;
    bool empty() const { return head == events.size(); }
    void compact();
  };
  StereoSource() = default;
  void refill(Camera camera);

  std::array<std::unique_ptr<EventReader>, 2> readers_;  // [1] empty for a single file
  std::array<Pending, 2> pending_;
  EventChunk scratch_;
  bool has_ground_truth_ = false;
};

}  // namespace threefold
