#include "io/byte_source.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "io/stream_error.hpp"

namespace threefold {

ByteSource::ByteSource(const std::filesystem::path& path, size_t block_bytes)
    : path_(path), buffer_(block_bytes) {
  file_.reset(std::fopen(path.c_str(), "rb"));
  if (!file_) {
    throw StreamError(path, {}, BadRecordKind::bad_header,
                      std::string("cannot open: ") + std::strerror(errno));
  }
  if (std::filesystem::is_directory(path)) {
    throw StreamError(path, {}, BadRecordKind::bad_header, "is a directory, not an event file");
  }
}

ByteSource::ByteSource(std::vector<uint8_t> bytes, std::filesystem::path name)
    : path_(std::move(name)), buffer_(std::move(bytes)), end_(buffer_.size()), eof_(true) {}

void ByteSource::refill(size_t want) {
  if (eof_ || !file_) return;
  if (begin_ > 0) {
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  if (buffer_.size() < want) buffer_.resize(want);
  while (end_ < want && !eof_) {
    const size_t got = std::fread(buffer_.data() + end_, 1, buffer_.size() - end_, file_.get());
    end_ += got;
    if (got == 0) eof_ = true;
  }
}

std::span<const uint8_t> ByteSource::peek(size_t want) {
  if (end_ - begin_ < want) refill(std::max(want, buffer_.size()));
  return {buffer_.data() + begin_, end_ - begin_};
}

std::span<const uint8_t> ByteSource::available() {
  if (end_ == begin_) refill(buffer_.size());
  return {buffer_.data() + begin_, end_ - begin_};
}

void ByteSource::consume(size_t n) {
  n = std::min(n, end_ - begin_);
  begin_ += n;
  consumed_offset_ += n;
}

bool ByteSource::at_end() { return available().empty(); }

}  // namespace threefold
