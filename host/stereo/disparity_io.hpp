#pragma once
// Disparity events on disk: a small binary format (exact, compact) and CSV (t,x,y,d,sad).
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "stereo/stereo_params.hpp"

namespace threefold {

// Disparity events written as they come (OUT.bin and OUT.csv, either path may be empty), so a
// stream of any length is written in the memory of one batch. close() reports a failed write.
class DisparityWriter {
 public:
  DisparityWriter(std::filesystem::path binary_path, std::filesystem::path csv_path, int width,
                  int height);
  void write(std::span<const DisparityEvent> events);
  void close();
  uint64_t events_written() const { return events_; }

 private:
  std::filesystem::path binary_path_, csv_path_;
  std::ofstream binary_, csv_;
  std::vector<char> binary_buffer_;
  fmt::memory_buffer csv_buffer_;
  uint64_t events_ = 0;
};

// Binary: a `%` header naming the format and size, then 20-byte little-endian records
// `i64 t_us, u16 x, u16 y, u16 disparity, u16 reserved (0), u32 sad`.
void write_disparity_binary(const std::filesystem::path& path,
                            std::span<const DisparityEvent> events, int width, int height);
void write_disparity_csv(const std::filesystem::path& path, std::span<const DisparityEvent> events);
// Reads either format (sniffed); throws StreamError naming the byte or line on bad input.
std::vector<DisparityEvent> read_disparity_events(const std::filesystem::path& path);
// The sensor size in a binary file's header; nothing for CSV, which has none.
std::optional<std::pair<int, int>> disparity_file_sensor_size(const std::filesystem::path& path);

}  // namespace threefold
