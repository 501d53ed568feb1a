// A seed host program's packets: the same from memory and from a StereoSource read one packet
// ahead, with the first and last packets marked and every event counted once.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <string>

#include "designs/event_packets.hpp"
#include "support/test_files.hpp"

namespace threefold {
namespace {

struct Packet {
  std::vector<int> x;
  bool first, last;
  bool operator==(const Packet&) const = default;
};

std::vector<Packet> all_packets(EventPackets& packets) {
  std::vector<Packet> out;
  do {
    Packet p{{}, packets.first(), packets.last()};
    for (const Event& e : packets.packet()) p.x.push_back(e.x);
    out.push_back(p);
  } while (packets.next());
  EXPECT_FALSE(packets.next());  // stays at the end
  return out;
}

// `count` events, x = 0, 1, ..., every third one from the right camera.
std::filesystem::path stream_file(int count) {
  std::string text;
  for (int i = 0; i < count; ++i) text += fmt::format("{} {} 0 1 {}\n", 10 * i, i, int(i % 3 == 2));
  return test::write_file(fmt::format("packets_{}.txt", count), text);
}

std::vector<Event> read_all(const std::filesystem::path& path) {
  auto source = StereoSource::open_single(path, {});
  std::vector<Event> events;
  for (EventChunk chunk; source.read(chunk);)
    events.insert(events.end(), chunk.events.begin(), chunk.events.end());
  return events;
}

TEST(EventPackets, FromASourceTheSameAsFromMemory) {
  for (int count : {1, 4, 5, 12, 23}) {
    const auto path = stream_file(count);
    const std::vector<Event> events = read_all(path);
    for (size_t packet_events : {1u, 4u, 5u, 64u}) {
      EventPackets from_memory(events, packet_events);
      auto source = StereoSource::open_single(path, {});
      EventPackets from_source(source, packet_events);
      const auto want = all_packets(from_memory);
      const auto got = all_packets(from_source);
      ASSERT_EQ(got, want) << count << " events, packets of " << packet_events;
      // ceil(count / packet_events) packets, all full but the last.
      const size_t packets = (size_t(count) + packet_events - 1) / packet_events;
      ASSERT_EQ(got.size(), packets);
      EXPECT_TRUE(got.front().first);
      EXPECT_TRUE(got.back().last);
      for (size_t k = 0; k + 1 < got.size(); ++k) {
        EXPECT_EQ(got[k].x.size(), packet_events);
        EXPECT_FALSE(got[k].last);
        EXPECT_EQ(got[k + 1].first, false);
      }
      EXPECT_EQ(from_source.input_events(), uint64_t(count));
      EXPECT_EQ(from_source.input_per_camera()[1], uint64_t(count / 3));
      EXPECT_EQ(from_source.input_per_camera(), from_memory.input_per_camera());
    }
  }
}

TEST(EventPackets, AnEmptyStreamIsOneEmptyPacket) {
  EventPackets packets({}, 4);
  EXPECT_TRUE(packets.packet().empty());
  EXPECT_TRUE(packets.first());
  EXPECT_TRUE(packets.last());
  EXPECT_FALSE(packets.next());
  EXPECT_EQ(packets.input_events(), 0u);
}

TEST(EventPackets, RefusesEmptyPackets) {
  EXPECT_THROW(EventPackets({}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace threefold
