#pragma once
// The YAML reading the testbench-file sections share, and the sweep file's reader with them:
// map entries with their key paths and lines, scalars, numbers and booleans, each failing with a
// TestbenchError that names the file, line and key.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "file/testbench_detail.hpp"
#include "file/testbench_file.hpp"

namespace threefold::testbench::detail {

// The file's one YAML document; TestbenchError for a syntax error (FILE:LINE:COL), an empty
// file ("empty file (LEAST)") or more than one document ("KIND file holds one YAML document").
YAML::Node load_single_document(const std::filesystem::path& path, const std::string& least,
                                const std::string& kind);

// "a map", "a list", "nothing", "'text'"
std::string describe(const YAML::Node& node);
// A C identifier: letters, digits and _, not starting with a digit.
bool is_identifier(const std::string& name);
// A YAML 1.2 number: decimal integers and floats, and 0x hexadecimal integers, with a sign.
std::optional<double> parse_number(const std::string& text);

// One key and its value in a YAML map, with the key path of the value.
struct Entry {
  std::string name;
  std::string key;  // "buffers.input"
  YAML::Node key_node, value;
};
const Entry* find(const std::vector<Entry>& entries, const std::string& name);

class Reader {
 public:
  explicit Reader(std::filesystem::path file);
  const std::filesystem::path& file() const { return file_; }

  YamlPlace place(const YAML::Node& node, const std::string& key) const;
  // A map entry's place: the line of its key, where a reader looks for it.
  YamlPlace place(const Entry& entry) const { return place(entry.key_node, entry.key); }
  [[noreturn]] void error(const YAML::Node& node, const std::string& key,
                          const std::string& message) const;
  [[noreturn]] void error(const Entry& entry, const std::string& message) const;

  // A path as written, relative to the testbench file's folder.
  std::filesystem::path resolve(const std::string& written) const;

  // The entries of a map, keys checked to be scalars given once.
  std::vector<Entry> entries(const YAML::Node& map, const std::string& key,
                             const std::string& expected) const;
  // The entries of a map whose keys must be among `allowed`.
  std::vector<Entry> fields(const YAML::Node& map, const std::string& key,
                            const std::vector<std::string>& allowed,
                            const std::string& expected) const;

  std::string text(const YAML::Node& node, const std::string& key,
                   const std::string& expected = "a name") const;
  std::string text(const Entry& e, const std::string& expected = "a name") const;
  double number(const YAML::Node& node, const YamlPlace& where) const;
  double number(const Entry& e) const { return number(e.value, place(e)); }
  // A whole number >= `min`, exact up to 2^64 - 1 when written in decimal.
  uint64_t whole(const YAML::Node& node, const YamlPlace& where, uint64_t min) const;
  uint64_t whole(const Entry& e, uint64_t min) const { return whole(e.value, place(e), min); }
  int small_whole(const Entry& e, uint64_t min) const;  // at most 2^31 - 1
  bool boolean(const Entry& e) const;                   // true or false

 private:
  std::filesystem::path file_;
  std::filesystem::path folder_;
};

// "buffers: a, b" or "the file declares no buffers", for messages naming a missing buffer.
std::string buffer_names(const Testbench& tb);
// The buffer an entry's value names; an error when there is none.
const BufferSpec& existing_buffer(const Reader& r, const Testbench& tb, const Entry& e);

// The buffers: section (buffer_section.cpp).
void read_buffers(const Reader& r, const Entry& section, Testbench& tb);

}  // namespace threefold::testbench::detail
