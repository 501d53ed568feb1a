// Every kind of bad input stops with a message naming the file, the byte or line, and the fault;
// with skip_bad the bad records are skipped and counted instead.
#include <gtest/gtest.h>

#include "io/open_reader.hpp"
#include "support/test_files.hpp"

namespace threefold {
namespace {

using test::append_text;
using test::append_u16;
using test::append_u32;

// A CD-layout DAT file with a 64x32 sensor and the given (t, x, y, p) records.
std::vector<uint8_t> cd_dat(std::initializer_list<std::array<uint32_t, 4>> records) {
  std::vector<uint8_t> bytes;
  append_text(bytes, "% Data file containing CD events.\n% Version 2\n% Width 64\n% Height 32\n");
  bytes.push_back(0x00);
  bytes.push_back(0x08);
  for (const auto& r : records) {
    append_u32(bytes, r[0]);
    append_u32(bytes, r[1] | r[2] << 14 | r[3] << 28);
  }
  return bytes;
}
constexpr size_t cd_dat_header_bytes = 69 + 2;  // text header + type + size

// Reads the whole file and returns the error message, or "" when it read cleanly.
std::string error_of(const std::filesystem::path& path, const ReadOptions& options = {}) {
  try {
    auto reader = open_reader(path, options);
    test::read_all(*reader);
  } catch (const StreamError& e) {
    return e.what();
  }
  return "";
}

BadRecordKind kind_of(const std::filesystem::path& path) {
  try {
    auto reader = open_reader(path);
    test::read_all(*reader);
  } catch (const StreamError& e) {
    return e.kind();
  }
  ADD_FAILURE() << "no error for " << path;
  return BadRecordKind::bad_value;
}

TEST(BadInput, HeaderSizeAssumptionHolds) {
  auto bytes = cd_dat({});
  EXPECT_EQ(bytes.size(), cd_dat_header_bytes);
}

TEST(BadInput, TruncatedDatRecordNamesItsOffset) {
  auto bytes = cd_dat({{10, 1, 2, 1}, {20, 3, 4, 0}});
  bytes.resize(bytes.size() - 3);  // the second record loses 3 of its 8 bytes
  const auto path = test::write_file("truncated.dat", bytes);
  const std::string message = error_of(path);
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("byte " + std::to_string(cd_dat_header_bytes + 8)), std::string::npos)
      << message;
  EXPECT_NE(message.find("truncated record: 5 of 8 bytes"), std::string::npos) << message;
  EXPECT_EQ(kind_of(path), BadRecordKind::truncated_record);
}

TEST(BadInput, TruncatedEvt3WordNamesItsOffset) {
  std::vector<uint8_t> bytes;
  append_text(bytes, "% evt 3.0\n");
  append_u16(bytes, 0x8000);
  bytes.push_back(0x01);
  const auto path = test::write_file("truncated.raw", bytes);
  EXPECT_NE(error_of(path).find("byte 12: truncated word"), std::string::npos) << error_of(path);
}

TEST(BadInput, GarbageHeaderIsRejected) {
  std::vector<uint8_t> bytes;
  append_text(bytes, "% this header goes on without ever ending");
  for (int i = 0; i < 5000; ++i) bytes.push_back('z');
  const auto path = test::write_file("garbage-header.dat", bytes);
  const std::string message = error_of(path);
  EXPECT_NE(message.find("byte "), std::string::npos) << message;
  EXPECT_NE(message.find("header"), std::string::npos) << message;
  EXPECT_EQ(kind_of(path), BadRecordKind::bad_header);
}

TEST(BadInput, UnknownHeaderFormatIsRejected) {
  std::vector<uint8_t> bytes;
  append_text(bytes, "% Date 2020-01-01\n% nothing that names a format\n");
  for (int b : {0x13, 0x80, 0xFF, 0x01, 0x99, 0x42}) bytes.push_back(static_cast<uint8_t>(b));
  const auto path = test::write_file("unknown-header.raw", bytes);
  EXPECT_NE(error_of(path).find("byte 0: the '%' header names no known format"), std::string::npos)
      << error_of(path);
}

TEST(BadInput, MissingHeaderOnBinaryDataIsRejected) {
  std::vector<uint8_t> bytes;
  for (int i = 0; i < 64; ++i) bytes.push_back(static_cast<uint8_t>(i * 37 + 1));
  const auto path = test::write_file("no-header.raw", bytes);
  const std::string message = error_of(path);
  EXPECT_NE(message.find("byte 0: binary data without a '%' header"), std::string::npos) << message;
}

TEST(BadInput, FormatOptionForcesAReader) {
  const auto path = test::write_file("events.bin", cd_dat({{10, 1, 2, 1}}));
  ReadOptions options;
  EXPECT_EQ(open_reader(path)->header().format, StreamFormat::dat_cd);
  options.format = StreamFormat::evt2;
  EXPECT_EQ(open_reader(path, options)->header().format, StreamFormat::evt2);
  // DAT bytes read as EVT 2.0 are nonsense, and the reader says where.
  EXPECT_NE(error_of(path, options).find("byte "), std::string::npos) << error_of(path, options);
}

TEST(BadInput, UnknownDatEventTypeIsRejected) {
  auto bytes = cd_dat({{10, 1, 2, 1}});
  bytes[cd_dat_header_bytes - 2] = 0x0C;
  const auto path = test::write_file("type.dat", bytes);
  const std::string message = error_of(path);
  EXPECT_NE(message.find("byte " + std::to_string(cd_dat_header_bytes - 2)), std::string::npos)
      << message;
  EXPECT_NE(message.find("event type 0x0c"), std::string::npos) << message;
}

TEST(BadInput, UnknownEvt2WordTypeIsRejected) {
  std::vector<uint8_t> bytes;
  append_text(bytes, "% evt 2.0\n");
  append_u32(bytes, 0x8u << 28 | 5);        // TIME_HIGH
  append_u32(bytes, 0x1u << 28 | 3 << 11);  // CD_ON
  append_u32(bytes, 0x3u << 28);            // reserved type
  const auto path = test::write_file("type.raw", bytes);
  EXPECT_NE(error_of(path).find("byte 18: unknown EVT 2.0 word type 0x3"), std::string::npos)
      << error_of(path);
  EXPECT_EQ(kind_of(path), BadRecordKind::unknown_event_type);
}

TEST(BadInput, UnknownEvt3WordTypeIsRejected) {
  std::vector<uint8_t> bytes;
  append_text(bytes, "% evt 3.0\n");
  append_u16(bytes, 0x8000);
  append_u16(bytes, 0x1234);
  const auto path = test::write_file("type3.raw", bytes);
  EXPECT_NE(error_of(path).find("byte 12: unknown EVT 3.0 word type 0x1"), std::string::npos)
      << error_of(path);
}

TEST(BadInput, CoordinatesOutsideTheSensorAreRejected) {
  const auto path = test::write_file("outside.dat", cd_dat({{10, 1, 2, 1}, {11, 64, 2, 1}}));
  const std::string message = error_of(path);
  EXPECT_NE(message.find("byte " + std::to_string(cd_dat_header_bytes + 8)), std::string::npos)
      << message;
  EXPECT_NE(message.find("(64, 2) outside the 64x32 sensor"), std::string::npos) << message;
  EXPECT_EQ(kind_of(path), BadRecordKind::outside_sensor);
}

TEST(BadInput, TextCoordinatesOutsideAGivenSensorAreRejected) {
  const auto path = test::write_file("outside.txt", "1 5 5 1\n2 9 3 1\n");
  ReadOptions options;
  options.width = 8;
  options.height = 8;
  EXPECT_NE(error_of(path, options).find("line 2: event at (9, 3) outside the 8x8 sensor"),
            std::string::npos)
      << error_of(path, options);
}

TEST(BadInput, TimestampsGoingBackwardsAreRejected) {
  const auto path =
      test::write_file("backwards.dat", cd_dat({{10, 1, 2, 1}, {20, 1, 2, 1}, {15, 1, 2, 1}}));
  const std::string message = error_of(path);
  EXPECT_NE(message.find("byte " + std::to_string(cd_dat_header_bytes + 16) +
                         ": timestamp 15 us after 20 us"),
            std::string::npos)
      << message;
}

TEST(BadInput, TextTimestampsGoingBackwardsNameTheLineAndCamera) {
  const auto path =
      test::write_file("backwards.txt", "10 1 1 1 0\n5 1 1 1 1\n20 1 1 1 0\n12 1 1 1 0\n");
  EXPECT_NE(error_of(path).find("line 4: timestamp 12 us after 20 us on the left camera"),
            std::string::npos)
      << error_of(path);
}

TEST(BadInput, EmptyFileIsRejected) {
  const auto path = test::write_file("empty.dat", std::vector<uint8_t>{});
  EXPECT_NE(error_of(path).find("byte 0: empty file"), std::string::npos) << error_of(path);
}

TEST(BadInput, TextLineWithWrongColumnCountNamesTheLine) {
  const auto path = test::write_file("columns.txt", "1 2 3 1 0\n2 2 3 1 1\n3 2 3\n");
  const std::string message = error_of(path);
  EXPECT_NE(message.find("line 3: 3 columns, expected 5"), std::string::npos) << message;
  EXPECT_EQ(kind_of(path), BadRecordKind::wrong_column_count);
}

TEST(BadInput, TextFirstLineWithTooFewColumnsSaysHowManyAreNeeded) {
  const auto path = test::write_file("three.txt", "1 2 3\n2 2 3\n");
  const std::string message = error_of(path);
  EXPECT_NE(message.find("line 1: 3 columns, expected 4 to 6 (t x y p [camera [gt]])"),
            std::string::npos)
      << message;
}

TEST(BadInput, CsvLineWithWrongColumnCountNamesTheLine) {
  const auto path = test::write_file("columns.csv", "x,y,p,t\n1,2,1,10\n1,2,1,20,7\n");
  EXPECT_NE(error_of(path).find("line 3: 5 columns, expected 4 (x,y,p,t)"), std::string::npos)
      << error_of(path);
}

// A header of column names is read, not skipped: a CSV file in t,x,y,p order is not silently
// read as x,y,p,t, and names threefold does not know are an error naming them.
TEST(BadInput, CsvHeaderNamesTheColumnOrder) {
  const auto named = test::write_file("named.csv", "timestamp,x,y,polarity\n10,1,2,1\n20,3,4,0\n");
  const auto plain = test::write_file("plain.csv", "1,2,1,10\n3,4,0,20\n");
  const std::vector<Event> want = test::read_all(plain);
  ASSERT_EQ(want.size(), 2u);
  EXPECT_EQ(test::read_all(named), want);
  const auto text = test::write_file("named.txt", "x y t p camera\n1 2 10 1 0\n3 4 20 0 1\n");
  const std::vector<Event> got = test::read_all(text);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].x, 3);
  EXPECT_EQ(got[1].t_us, 20);
  EXPECT_EQ(got[1].camera, Camera::right);
}

TEST(BadInput, UnknownColumnNamesAreAnError) {
  const auto path = test::write_file("unknown.csv", "a,b,c,d\n1,2,1,10\n");
  const std::string message = error_of(path);
  EXPECT_NE(message.find("line 1: column names 'a,b,c,d': expected x, y, p and t in any order"),
            std::string::npos)
      << message;
  const auto twice = test::write_file("twice.csv", "x,x,p,t\n1,2,1,10\n");
  EXPECT_NE(error_of(twice).find("column names 'x,x,p,t'"), std::string::npos) << error_of(twice);
  const auto misplaced = test::write_file("misplaced.txt", "t x camera p y\n1 2 0 1 3\n");
  EXPECT_NE(error_of(misplaced).find("column names 't x camera p y'"), std::string::npos)
      << error_of(misplaced);
}

// A file in seconds read as microseconds rounds every time to 0 or 1: counted, with the first,
// so the commands can warn instead of running on garbage times.
TEST(BadInput, FractionsOfAMicrosecondAreCounted) {
  const auto seconds = test::write_file("seconds.txt", "0.000100 1 2 1\n0.000250 3 4 0\n2 5 6 1\n");
  auto reader = open_reader(seconds);
  EXPECT_EQ(test::read_all(*reader).size(), 3u);
  EXPECT_EQ(reader->rounded_time_events(), 2u);
  EXPECT_EQ(reader->first_rounded_time(), "line 1: '0.000100'");
  ReadOptions in_seconds;
  in_seconds.time_unit = TimeUnit::seconds;
  auto right_unit = open_reader(seconds, in_seconds);
  EXPECT_EQ(test::read_all(*right_unit).size(), 3u);
  EXPECT_EQ(right_unit->rounded_time_events(), 0u);
}

// --dat-layout legacy on a CD file would read x and y from the wrong bits without a word: the
// bits the legacy layout lacks make each such record a bad record, naming why.
TEST(BadInput, LegacyLayoutOnACdFileIsAnError) {
  const auto path = test::write_file("cd-as-legacy.dat", cd_dat({{10, 1, 20, 1}, {20, 3, 4, 0}}));
  ReadOptions legacy;
  legacy.dat_layout = DatLayoutChoice::legacy;
  const std::string message = error_of(path, legacy);
  EXPECT_NE(message.find("uses bits above 17, which the legacy layout does not have (layout: "
                         "given by option): a CD-layout file? (--dat-layout cd)"),
            std::string::npos)
      << message;
  EXPECT_EQ(error_of(path), "");  // read as what it is
}

TEST(BadInput, NotANumberNamesTheLine) {
  const auto path = test::write_file("nan.txt", "1 2 3 1\n2 two 3 1\n");
  EXPECT_NE(error_of(path).find("line 2: x, y, p '"), std::string::npos) << error_of(path);
}

TEST(BadInput, SkipBadCountsAndReportsInsteadOfStopping) {
  auto bytes = cd_dat({{10, 1, 2, 1}, {20, 1, 2, 1}, {15, 1, 2, 1}, {25, 99, 2, 1}, {30, 3, 3, 0}});
  bytes.resize(bytes.size() + 3, 0xAB);
  const auto path = test::write_file("mixed.dat", bytes);
  ReadOptions options;
  options.skip_bad = true;
  auto reader = open_reader(path, options);
  const auto events = test::read_all(*reader);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].t_us, 10);
  EXPECT_EQ(events[1].t_us, 20);
  EXPECT_EQ(events[2].t_us, 30);
  const BadRecordLog& log = reader->bad_records();
  EXPECT_EQ(log.total(), 3u);
  EXPECT_EQ(log.count(BadRecordKind::outside_sensor), 1u);
  EXPECT_EQ(log.count(BadRecordKind::time_backwards), 1u);
  EXPECT_EQ(log.count(BadRecordKind::truncated_record), 1u);
  EXPECT_NE(log.summary().find("coordinates outside the sensor"), std::string::npos);
}

TEST(BadInput, SkipBadInTextSkipsLines) {
  const auto path = test::write_file("mixed.txt", "1 2 3 1\n2 2 3\n3 4 4 0\n");
  ReadOptions options;
  options.skip_bad = true;
  auto reader = open_reader(path, options);
  EXPECT_EQ(test::read_all(*reader).size(), 2u);
  EXPECT_EQ(reader->bad_records().count(BadRecordKind::wrong_column_count), 1u);
}

}  // namespace
}  // namespace threefold
