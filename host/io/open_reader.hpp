#pragma once
// Opens an event file by its content (never its extension) and returns the right reader.
#include <filesystem>
#include <memory>
#include <optional>

#include "io/event_reader.hpp"

namespace threefold {

std::unique_ptr<EventReader> open_reader(const std::filesystem::path& path,
                                         const ReadOptions& options = {},
                                         std::optional<StreamFormat> forced_format = {});
std::unique_ptr<EventReader> open_reader(ByteSource source, const ReadOptions& options = {},
                                         std::optional<StreamFormat> forced_format = {});

}  // namespace threefold
