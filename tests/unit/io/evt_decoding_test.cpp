// EVT 2.0 and 3.0 decoding details: time bases, vectors, wraps and TIME_LOW back-steps.
#include <gtest/gtest.h>

#include "io/open_reader.hpp"
#include "support/test_files.hpp"

namespace threefold {
namespace {

using test::append_text;
using test::append_u16;
using test::append_u32;

TEST(Evt2, TimeHighAndLowCombine) {
  std::vector<uint8_t> bytes;
  append_text(bytes, "% evt 2.0\n% format EVT2;height=480;width=640\n");
  append_u32(bytes, 0x8u << 28 | 100);                         // time high = 100 << 6
  append_u32(bytes, 0x1u << 28 | 5u << 22 | 17u << 11 | 33u);  // ON at x 17, y 33, t low 5
  append_u32(bytes, 0xAu << 28);                               // a trigger: not a CD event
  append_u32(bytes, 0x0u << 28 | 7u << 22 | 639u << 11 | 479u);
  auto reader = open_reader(test::write_file("a.raw", bytes));
  EXPECT_EQ(reader->header().width, 640);
  const auto events = test::read_all(*reader);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0], (Event{6405, 17, 33, 1, Camera::left}));
  EXPECT_EQ(events[1], (Event{6407, 639, 479, -1, Camera::left}));
  EXPECT_EQ(reader->trigger_words(), 1u) << "the trigger is counted, not dropped unseen";
}

std::vector<uint8_t> evt3_header() {
  std::vector<uint8_t> bytes;
  append_text(bytes, "% evt 3.0\n");
  return bytes;
}

TEST(Evt3, VectorsExpandFromTheBaseX) {
  auto bytes = evt3_header();
  append_u16(bytes, 0x8000 | 1);               // TIME_HIGH 1
  append_u16(bytes, 0x6000 | 10);              // TIME_LOW 10 -> t = 4106
  append_u16(bytes, 0x0000 | 7);               // y = 7
  append_u16(bytes, 0x3000 | 1 << 11 | 20);    // base x 20, ON
  append_u16(bytes, 0x4000 | 0b100000000101);  // x 20, 22, 31
  append_u16(bytes, 0x5000 | 0b00000011);      // x 32, 33
  append_u16(bytes, 0x2000 | 5);               // single OFF at x 5
  auto reader = open_reader(test::write_file("v.raw", bytes));
  const auto events = test::read_all(*reader);
  ASSERT_EQ(events.size(), 6u);
  const int expected_x[] = {20, 22, 31, 32, 33, 5};
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(events[i].x, expected_x[i]);
    EXPECT_EQ(events[i].y, 7);
    EXPECT_EQ(events[i].t_us, 4106);
    EXPECT_EQ(events[i].polarity, i < 5 ? 1 : -1);
  }
}

TEST(Evt3, SmallTimeLowBackStepIsNotAWrap) {
  auto bytes = evt3_header();
  append_u16(bytes, 0x8000 | 2);
  append_u16(bytes, 0x6000 | 100);
  append_u16(bytes, 0x0000 | 1);
  append_u16(bytes, 0x2000 | 1);   // t = 2*4096 + 100
  append_u16(bytes, 0x6000 | 97);  // steps back 3 us inside the same TIME_HIGH period
  append_u16(bytes, 0x2000 | 2);
  append_u16(bytes, 0x6000 | 120);
  append_u16(bytes, 0x2000 | 3);
  auto reader = open_reader(test::write_file("b.raw", bytes));
  const auto events = test::read_all(*reader);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].t_us, 8292);
  EXPECT_EQ(events[1].t_us, 8292);  // held at the newest time, not pushed a period ahead
  EXPECT_EQ(events[2].t_us, 8312);
  EXPECT_EQ(reader->held_time_events(), 1u);
}

TEST(Evt3, TimeHighWrapAddsTheFullPeriod) {
  auto bytes = evt3_header();
  append_u16(bytes, 0x8000 | 0xFFF);
  append_u16(bytes, 0x6000 | 0xFF0);
  append_u16(bytes, 0x2000 | 1);
  append_u16(bytes, 0x8000 | 0x000);  // the 24-bit counter wrapped
  append_u16(bytes, 0x6000 | 0x005);
  append_u16(bytes, 0x2000 | 2);
  auto reader = open_reader(test::write_file("w.raw", bytes));
  const auto events = test::read_all(*reader);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].t_us, 0xFFFFF0);
  EXPECT_EQ(events[1].t_us, (int64_t{1} << 24) + 5);
}

TEST(Evt3, LargeBackStepIsAnError) {
  auto bytes = evt3_header();
  append_u16(bytes, 0x8000 | 2);
  append_u16(bytes, 0x6000 | 1000);
  append_u16(bytes, 0x2000 | 1);
  append_u16(bytes, 0x6000 | 10);
  append_u16(bytes, 0x2000 | 2);
  auto reader = open_reader(test::write_file("c.raw", bytes));
  try {
    test::read_all(*reader);
    FAIL() << "no error";
  } catch (const StreamError& e) {
    EXPECT_EQ(e.kind(), BadRecordKind::time_backwards);
    EXPECT_NE(std::string(e.what()).find("byte 18"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace threefold
