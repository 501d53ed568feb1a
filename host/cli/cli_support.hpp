#pragma once
// Options and helpers every subcommand that reads event files shares.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

#include "io/event_reader.hpp"
#include "io/read_options.hpp"

namespace threefold::cli {

// Adds --skip-bad, --sensor, --dat-layout, --time-unit, --one-based, --polarity, --left-camera.
void add_read_options(CLI::App& command, ReadOptions& options);

// "1234567" -> "1,234,567"
std::string with_commas(uint64_t value);
// 12.3 Mev/s, 450.0 kev/s, 50 ev/s
std::string format_rate(double events_per_s);

// Prints the skipped-record report of a reader to stderr when anything was skipped.
void report_bad_records(const EventReader& reader);

}  // namespace threefold::cli
