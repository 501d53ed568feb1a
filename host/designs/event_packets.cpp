#include "designs/event_packets.hpp"

#include <algorithm>
#include <stdexcept>

namespace threefold {

EventPackets::EventPackets(std::span<const Event> events, size_t packet_events)
    : packet_events_(packet_events), memory_(events) {
  if (packet_events_ == 0) throw std::invalid_argument("packets of 0 events");
  packet_ = memory_.first(std::min(packet_events_, memory_.size()));
  count(packet_);
}

EventPackets::EventPackets(StereoSource& source, size_t packet_events)
    : packet_events_(packet_events), source_(&source) {
  if (packet_events_ == 0) throw std::invalid_argument("packets of 0 events");
  read_ahead();
  current_.swap(ahead_);
  read_ahead();
  packet_ = current_;
  count(packet_);
}

void EventPackets::read_ahead() {
  ahead_.clear();
  while (ahead_.size() < packet_events_ && source_->read(chunk_, packet_events_ - ahead_.size()))
    ahead_.insert(ahead_.end(), chunk_.events.begin(), chunk_.events.end());
}

bool EventPackets::last() const {
  if (source_) return ahead_.empty();
  return size_t(packet_.data() - memory_.data()) + packet_.size() >= memory_.size();
}

bool EventPackets::next() {
  if (last()) return false;
  ++index_;
  if (source_) {
    current_.swap(ahead_);
    read_ahead();
    packet_ = current_;
  } else {
    const size_t begin = size_t(packet_.data() - memory_.data()) + packet_.size();
    packet_ = memory_.subspan(begin, std::min(packet_events_, memory_.size() - begin));
  }
  count(packet_);
  return true;
}

void EventPackets::count(std::span<const Event> packet) {
  input_events_ += packet.size();
  for (const Event& e : packet) ++input_per_camera_[static_cast<size_t>(e.camera)];
}

}  // namespace threefold
