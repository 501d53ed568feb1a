#pragma once
// Disparity events on disk: a small binary format (exact, compact) and CSV (t,x,y,d,sad).
#include <filesystem>
#include <span>
#include <vector>

#include "stereo/stereo_params.hpp"

namespace threefold {

// Binary: a `%` header naming the format and size, then 20-byte little-endian records
// `i64 t_us, u16 x, u16 y, u16 disparity, u16 reserved (0), u32 sad`.
void write_disparity_binary(const std::filesystem::path& path,
                            std::span<const DisparityEvent> events, int width, int height);
void write_disparity_csv(const std::filesystem::path& path, std::span<const DisparityEvent> events);
// Reads either format (sniffed); throws StreamError naming the byte or line on bad input.
std::vector<DisparityEvent> read_disparity_events(const std::filesystem::path& path);

}  // namespace threefold
