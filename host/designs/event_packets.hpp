#pragma once
// The stream a seed host program reads, packet by packet, in the canonical merged order: from
// memory, or from a StereoSource read as it goes, one packet ahead (a host program must know
// whether the packet it sends is the last), so a stream of any length runs in bounded memory.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "io/stereo_source.hpp"

namespace threefold {

class EventPackets {
 public:
  EventPackets(std::span<const Event> events, size_t packet_events);
  EventPackets(StereoSource& source, size_t packet_events);

  // The current packet: packet_events events, fewer in the last; empty only for an empty stream,
  // which is still one (empty) packet.
  std::span<const Event> packet() const { return packet_; }
  bool first() const { return index_ == 0; }
  bool last() const;
  bool next();  // to the following packet; false after the last

  // The events of the packets handed out so far.
  uint64_t input_events() const { return input_events_; }
  const std::array<uint64_t, 2>& input_per_camera() const { return input_per_camera_; }

 private:
  void read_ahead();
  void count(std::span<const Event> packet);

  size_t packet_events_;
  std::span<const Event> memory_;  // the whole stream, when it is in memory
  StereoSource* source_ = nullptr;
  std::vector<Event> current_, ahead_;
  EventChunk chunk_;
  std::span<const Event> packet_;
  uint64_t index_ = 0;
  uint64_t input_events_ = 0;
  std::array<uint64_t, 2> input_per_camera_{};
};

}  // namespace threefold
