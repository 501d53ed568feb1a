#include "support/test_files.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "io/open_reader.hpp"

namespace threefold::test {

std::filesystem::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "threefold";
  for (char& c : name)
    if (c == '/') c = '_';
  const auto dir = std::filesystem::temp_directory_path() / "threefold-tests" / name;
  static std::string prepared;
  if (prepared != name) {
    std::filesystem::remove_all(dir);
    prepared = name;
  }
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path write_file(const std::string& name, const std::vector<uint8_t>& bytes) {
  const auto path = temp_dir() / name;
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  return path;
}

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  return write_file(name, std::vector<uint8_t>(text.begin(), text.end()));
}

std::filesystem::path streams_dir() {
  const char* dir = std::getenv("THREEFOLD_STREAMS_DIR");
  std::filesystem::path path = dir ? dir : THREEFOLD_DEFAULT_STREAMS_DIR;
  return std::filesystem::is_directory(path) ? path : std::filesystem::path{};
}

std::filesystem::path source_dir() { return THREEFOLD_SOURCE_DIR; }
std::filesystem::path binary_dir() { return THREEFOLD_BINARY_DIR; }

void append_text(std::vector<uint8_t>& bytes, const std::string& text) {
  bytes.insert(bytes.end(), text.begin(), text.end());
}
void append_u16(std::vector<uint8_t>& bytes, uint16_t value) {
  bytes.push_back(static_cast<uint8_t>(value));
  bytes.push_back(static_cast<uint8_t>(value >> 8));
}
void append_u32(std::vector<uint8_t>& bytes, uint32_t value) {
  append_u16(bytes, static_cast<uint16_t>(value));
  append_u16(bytes, static_cast<uint16_t>(value >> 16));
}

std::vector<Event> read_all(EventReader& reader, size_t chunk_events,
                            std::vector<float>* ground_truth) {
  std::vector<Event> events;
  EventChunk chunk;
  while (reader.read(chunk, chunk_events)) {
    events.insert(events.end(), chunk.events.begin(), chunk.events.end());
    if (ground_truth)
      ground_truth->insert(ground_truth->end(), chunk.ground_truth.begin(),
                           chunk.ground_truth.end());
  }
  return events;
}

std::vector<Event> read_all(const std::filesystem::path& path, const ReadOptions& options) {
  auto reader = open_reader(path, options);
  return read_all(*reader);
}

}  // namespace threefold::test
