#include "io/event_writer.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace threefold {
namespace {

class FileWriter : public EventWriter {
 public:
  FileWriter(const std::filesystem::path& path) : path_(path) {
    file_ = std::fopen(path.c_str(), "wb");
    if (!file_) fail(std::string("cannot create: ") + std::strerror(errno));
    buffer_.reserve(buffer_bytes);
  }
  ~FileWriter() override {
    if (file_) std::fclose(file_);
  }

  void finish() override {
    if (!file_) return;
    flush();
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!closed) fail(std::string("cannot write: ") + std::strerror(errno));
  }

 protected:
  static constexpr size_t buffer_bytes = size_t{1} << 20;

  [[noreturn]] void fail(const std::string& reason) const {
    throw std::runtime_error(fmt::format("{}: {}", path_.string(), reason));
  }
  void append(const void* data, size_t n) {
    const auto* bytes = static_cast<const char*>(data);
    buffer_.insert(buffer_.end(), bytes, bytes + n);
    if (buffer_.size() >= buffer_bytes) flush();
  }
  void append(std::string_view text) { append(text.data(), text.size()); }
  void flush() {
    if (buffer_.empty()) return;
    if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
      fail(std::string("cannot write: ") + std::strerror(errno));
    buffer_.clear();
  }

  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
};

class DatWriter final : public FileWriter {
 public:
  DatWriter(const std::filesystem::path& path, bool legacy, const WriteOptions& options)
      : FileWriter(path), legacy_(legacy) {
    if (legacy) {
      append("% produced by threefold\n% Layout legacy x:9 y:8 p:1\n");
    } else {
      append("% Data file containing CD events.\n% Version 2\n% Layout cd x:14 y:14 p:4\n");
    }
    if (options.width > 0 && options.height > 0)
      append(fmt::format("% Width {}\n% Height {}\n", options.width, options.height));
    const uint8_t type_and_size[2] = {0x00, 0x08};
    append(type_and_size, 2);
  }
  ~DatWriter() override {
    try {
      finish();
    } catch (...) {
    }
  }

  void write(std::span<const Event> events, std::span<const float>) override {
    for (const Event& e : events) {
      const uint32_t x_limit = legacy_ ? 1u << 9 : 1u << 14;
      const uint32_t y_limit = legacy_ ? 1u << 8 : 1u << 14;
      if (e.x >= x_limit || e.y >= y_limit)
        fail(fmt::format("event at ({}, {}) does not fit the {} DAT layout", e.x, e.y,
                         legacy_ ? "legacy x:9 y:8" : "CD x:14 y:14"));
      if (e.t_us < 0 || e.t_us > 0xFFFFFFFFll)
        fail(fmt::format("timestamp {} us does not fit DAT's 32 bits", e.t_us));
      const uint32_t p = e.polarity > 0 ? 1u : 0u;
      const uint32_t t = static_cast<uint32_t>(e.t_us);
      const uint32_t data =
          legacy_ ? (e.x | uint32_t{e.y} << 9 | p << 17) : (e.x | uint32_t{e.y} << 14 | p << 28);
      append(&t, 4);
      append(&data, 4);
    }
  }

 private:
  bool legacy_;
};

class TextWriter final : public FileWriter {
 public:
  TextWriter(const std::filesystem::path& path, bool csv, const WriteOptions& options)
      : FileWriter(path), csv_(csv), options_(options) {}
  ~TextWriter() override {
    try {
      finish();
    } catch (...) {
    }
  }

  void write(std::span<const Event> events, std::span<const float> ground_truth) override {
    fmt::memory_buffer line;
    for (size_t i = 0; i < events.size(); ++i) {
      const Event& e = events[i];
      line.clear();
      const int p01 = e.polarity > 0 ? 1 : 0;  // 0/1 reads back unambiguously
      if (csv_) {
        fmt::format_to(std::back_inserter(line), "{},{},{},{}\n", e.x, e.y, p01, e.t_us);
      } else {
        fmt::format_to(std::back_inserter(line), "{} {} {} {}", e.t_us, e.x, e.y, p01);
        if (options_.camera_column)
          fmt::format_to(std::back_inserter(line), " {}", static_cast<int>(e.camera));
        if (options_.ground_truth_column)
          fmt::format_to(std::back_inserter(line), " {}",
                         i < ground_truth.size() ? ground_truth[i] : 0.0f);
        line.push_back('\n');
      }
      append(line.data(), line.size());
    }
  }

 private:
  bool csv_;
  WriteOptions options_;
};

}  // namespace

std::unique_ptr<EventWriter> open_writer(const std::filesystem::path& path, StreamFormat format,
                                         const WriteOptions& options) {
  switch (format) {
    case StreamFormat::dat_cd:
      return std::make_unique<DatWriter>(path, false, options);
    case StreamFormat::dat_legacy:
      return std::make_unique<DatWriter>(path, true, options);
    case StreamFormat::text:
      return std::make_unique<TextWriter>(path, false, options);
    case StreamFormat::csv:
      return std::make_unique<TextWriter>(path, true, options);
    case StreamFormat::evt2:
    case StreamFormat::evt3:
      break;
  }
  throw std::runtime_error(fmt::format("{}: writing {} is not supported (write dat, text or csv)",
                                       path.string(), stream_format_name(format)));
}

std::optional<StreamFormat> format_for_extension(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".dat") return StreamFormat::dat_cd;
  if (ext == ".txt") return StreamFormat::text;
  if (ext == ".csv") return StreamFormat::csv;
  return std::nullopt;
}

}  // namespace threefold
