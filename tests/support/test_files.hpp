#pragma once
// Small helpers for tests that need files: a per-test temporary folder, byte builders, and the
// location of ../shared/streams.
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

#include "io/event.hpp"
#include "io/event_reader.hpp"

namespace threefold::test {

// A fresh, empty folder for the current test (under the system temp folder).
std::filesystem::path temp_dir();
std::filesystem::path write_file(const std::string& name, const std::vector<uint8_t>& bytes);
std::filesystem::path write_file(const std::string& name, const std::string& text);

// The shared recordings ($THREEFOLD_STREAMS_DIR, else ../shared/streams beside the checkout);
// an empty path when the folder is missing.
std::filesystem::path streams_dir();
std::filesystem::path source_dir();
std::filesystem::path binary_dir();  // the build folder (holds threefold and scene/)

// Little-endian appenders for building binary files.
void append_text(std::vector<uint8_t>& bytes, const std::string& text);
void append_u16(std::vector<uint8_t>& bytes, uint16_t value);
void append_u32(std::vector<uint8_t>& bytes, uint32_t value);

// Every event of a reader, read in chunks of `chunk_events`.
std::vector<Event> read_all(EventReader& reader, size_t chunk_events = 4096,
                            std::vector<float>* ground_truth = nullptr);
std::vector<Event> read_all(const std::filesystem::path& path, const ReadOptions& options = {});

}  // namespace threefold::test
