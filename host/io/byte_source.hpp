#pragma once
// Bounded-memory, offset-tracking input for the readers: a file read in large blocks, or bytes in
// memory (tests, fuzzers).
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace threefold {

class ByteSource {
 public:
  static constexpr size_t default_block_bytes = size_t{1} << 22;

  // Throws StreamError when the file cannot be opened.
  explicit ByteSource(const std::filesystem::path& path, size_t block_bytes = default_block_bytes);
  // Reads from memory; `name` stands in for the path in messages.
  ByteSource(std::vector<uint8_t> bytes, std::filesystem::path name);

  // At least `want` unconsumed bytes, fewer only at the end of the input.
  std::span<const uint8_t> peek(size_t want);
  // The unconsumed bytes already buffered, refilling once if there are none.
  std::span<const uint8_t> available();
  void consume(size_t n);
  bool at_end();
  uint64_t offset() const { return consumed_offset_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  void refill(size_t want);

  std::filesystem::path path_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_{nullptr, &std::fclose};
  std::vector<uint8_t> buffer_;
  size_t begin_ = 0;  // first unconsumed byte in buffer_
  size_t end_ = 0;    // one past the last valid byte in buffer_
  uint64_t consumed_offset_ = 0;
  bool eof_ = false;
};

}  // namespace threefold
