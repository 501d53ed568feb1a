#pragma once
// Writers for DAT (both layouts), text and CSV. Reading back what they wrote gives the same events.
#include <filesystem>
#include <memory>
#include <span>

#include "io/event.hpp"
#include "io/stream_format.hpp"

namespace threefold {

struct WriteOptions {
  int width = 0;  // sensor size written into DAT headers (0: unknown, omitted)
  int height = 0;
  bool camera_column = false;        // text: write the camera id (0 left, 1 right)
  bool ground_truth_column = false;  // text: write a sixth column (needs camera_column)
};

class EventWriter {
 public:
  virtual ~EventWriter() = default;
  // `ground_truth` is empty or one value per event.
  virtual void write(std::span<const Event> events, std::span<const float> ground_truth = {}) = 0;
  // Flushes and closes; throws on I/O errors. Called by the destructor if not called before.
  virtual void finish() = 0;
};

// Throws std::runtime_error naming the file when it cannot be created or an event does not fit
// the format (e.g. x >= 512 in the legacy DAT layout).
std::unique_ptr<EventWriter> open_writer(const std::filesystem::path& path, StreamFormat format,
                                         const WriteOptions& options = {});

// The format a path's extension suggests for writing (.dat, .txt, .csv); nullopt if none.
std::optional<StreamFormat> format_for_extension(const std::filesystem::path& path);

}  // namespace threefold
