#pragma once
// The streaming interface every format reader implements: events in chunks, bounded memory.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/byte_source.hpp"
#include "io/event.hpp"
#include "io/percent_header.hpp"
#include "io/read_options.hpp"
#include "io/read_summary.hpp"
#include "io/stream_error.hpp"
#include "io/stream_format.hpp"

namespace threefold {

struct EventChunk {
  std::vector<Event> events;
  std::vector<float> ground_truth;  // one per event when the stream carries it, else empty
  void clear() {
    events.clear();
    ground_truth.clear();
  }
};

class EventReader {
 public:
  static constexpr size_t default_chunk_events = size_t{1} << 16;
  virtual ~EventReader() = default;

  // Replaces `chunk` with up to `max_events` further events; false once the stream is exhausted.
  virtual bool read(EventChunk& chunk, size_t max_events = default_chunk_events) = 0;

  const StreamHeader& header() const { return header_; }
  const BadRecordLog& bad_records() const { return bad_records_; }
  // Events whose time was held at the stream's newest time (EVT 3.0 TIME_LOW back-steps).
  uint64_t held_time_events() const { return held_time_events_; }
  // RAW words that are not CD events: external triggers, and others (vendor extensions,
  // continuations). Not decoded, but counted so that nothing is dropped unseen.
  uint64_t trigger_words() const { return trigger_words_; }
  uint64_t other_words() const { return other_words_; }
  const std::filesystem::path& path() const { return source_.path(); }
  // Text times with a fraction of a microsecond, rounded to whole microseconds: a file in
  // seconds read as microseconds shows here. The first one as "line N: 'text'".
  uint64_t rounded_time_events() const { return rounded_time_events_; }
  const std::string& first_rounded_time() const { return first_rounded_time_; }
  ReadSummary summary() const {
    return {path(), bad_records_, rounded_time_events_, first_rounded_time_};
  }

 protected:
  EventReader(ByteSource source, ReadOptions options)
      : source_(std::move(source)), options_(options) {}

  // Throws, or under --skip-bad counts the record; returns normally only when skipping.
  void bad_record(FileLocation where, BadRecordKind kind, const std::string& reason);
  // Sensor size from the `%` header, overridden by the options; sets limit_x_ and limit_y_
  // (unchecked, all ones, when unknown).
  void adopt_geometry(const PercentHeader& percent);
  // The buffered bytes from the current position, a whole number of `unit_bytes` or more; empty
  // at the end. A partial unit at the end is consumed and reported as a truncated `unit_name`.
  std::span<const uint8_t> whole_units(size_t unit_bytes, const char* unit_name);

  ByteSource source_;
  ReadOptions options_;
  StreamHeader header_;
  BadRecordLog bad_records_;
  uint64_t held_time_events_ = 0;
  uint64_t rounded_time_events_ = 0;
  std::string first_rounded_time_;
  uint64_t trigger_words_ = 0;
  uint64_t other_words_ = 0;
  uint32_t limit_x_ = ~0u, limit_y_ = ~0u;
};

}  // namespace threefold
