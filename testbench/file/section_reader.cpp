// The YAML reading the testbench-file sections share: entries, scalars, numbers, places.
#include "file/section_reader.hpp"

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>

namespace threefold::testbench::detail {

std::string describe(const YAML::Node& node) {
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  if (node.IsScalar()) return fmt::format("'{}'", node.Scalar());
  return "nothing";
}

bool is_identifier(const std::string& name) {
  if (name.empty() || (name[0] >= '0' && name[0] <= '9')) return false;
  for (const char c : name)
    if (!(c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')))
      return false;
  return true;
}

std::optional<double> parse_number(const std::string& text) {
  std::string_view s = text;
  bool negative = false;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    negative = s[0] == '-';
    s.remove_prefix(1);
  }
  // from_chars also takes "inf" and "nan": a number starts with a digit or a point.
  if (s.empty() || !((s[0] >= '0' && s[0] <= '9') || s[0] == '.')) return std::nullopt;
  double value = 0;
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    uint64_t bits = 0;
    const auto [end, ec] = std::from_chars(s.data() + 2, s.data() + s.size(), bits, 16);
    if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
    value = static_cast<double>(bits);
  } else {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  }
  return negative ? -value : value;
}

namespace {

std::string read_text(const std::filesystem::path& path) {
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                             &std::fclose);
  if (!file)
    throw TestbenchError(fmt::format("{}: cannot read: {}", path.string(), std::strerror(errno)));
  std::string text;
  char block[1 << 16];
  size_t n = 0;
  while ((n = std::fread(block, 1, sizeof block, file.get())) > 0) text.append(block, n);
  if (std::ferror(file.get()))
    throw TestbenchError(fmt::format("{}: cannot read: {}", path.string(), std::strerror(errno)));
  return text;
}

// Where each document's first node is, for the first two documents at most. yaml-cpp 0.7's
// LoadAll loops for ever on some malformed inputs, allocating until the process dies (its parser
// keeps reporting a document it does not consume; jbeder/yaml-cpp#1319, found by fuzz_testbench):
// its parser, asked no more than twice, cannot.
class DocumentPlaces final : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> first_nodes;

  void OnDocumentStart(const YAML::Mark& mark) override {
    first_nodes.push_back(mark);
    node_seen_ = false;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnMapEnd() override {}

 private:
  void node(const YAML::Mark& mark) {
    if (!node_seen_ && !first_nodes.empty()) first_nodes.back() = mark;
    node_seen_ = true;
  }
  bool node_seen_ = false;
};

std::vector<YAML::Mark> first_two_documents(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentPlaces places;
  for (int document = 0; document < 2 && parser.HandleNextDocument(places); ++document) {
  }
  return places.first_nodes;
}

}  // namespace

YAML::Node load_single_document(const std::filesystem::path& path, const std::string& least,
                                const std::string& kind) {
  const std::string text = read_text(path);
  std::vector<YAML::Mark> documents;
  YAML::Node document;
  try {
    documents = first_two_documents(text);
    if (documents.size() == 1) document = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw TestbenchError(fmt::format("{}:{}:{}: error: {}", path.string(), e.mark.line + 1,
                                     e.mark.column + 1, e.msg));
  }
  if (documents.empty()) fail(YamlPlace{path, 1, ""}, fmt::format("empty file ({})", least));
  if (documents.size() > 1)
    fail(YamlPlace{path, documents[1].line + 1, ""},
         fmt::format("{} file holds one YAML document, this one has more", kind));
  return document;
}

const Entry* find(const std::vector<Entry>& entries, const std::string& name) {
  for (const Entry& e : entries)
    if (e.name == name) return &e;
  return nullptr;
}

Reader::Reader(std::filesystem::path file) : file_(std::move(file)) {
  folder_ = std::filesystem::absolute(file_).parent_path();
}

YamlPlace Reader::place(const YAML::Node& node, const std::string& key) const {
  const YAML::Mark mark = node.Mark();
  return YamlPlace{file_, mark.is_null() ? 0 : mark.line + 1, key};
}

void Reader::error(const YAML::Node& node, const std::string& key,
                   const std::string& message) const {
  fail(place(node, key), message);
}

void Reader::error(const Entry& entry, const std::string& message) const {
  fail(place(entry), message);
}

std::filesystem::path Reader::resolve(const std::string& written) const {
  return (folder_ / written).lexically_normal();
}

std::vector<Entry> Reader::entries(const YAML::Node& map, const std::string& key,
                                   const std::string& expected) const {
  if (!map.IsMap()) error(map, key, fmt::format("expected {}, got {}", expected, describe(map)));
  std::vector<Entry> result;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar())
      error(it->first, key, fmt::format("a key must be a name, not {}", describe(it->first)));
    const std::string name = it->first.Scalar();
    const std::string sub = key.empty() ? name : fmt::format("{}.{}", key, name);
    for (const Entry& e : result)
      if (e.name == name)
        error(it->first, sub, fmt::format("given twice (first on line {})", place(e).line));
    result.push_back(Entry{name, sub, it->first, it->second});
  }
  return result;
}

std::vector<Entry> Reader::fields(const YAML::Node& map, const std::string& key,
                                  const std::vector<std::string>& allowed,
                                  const std::string& expected) const {
  std::vector<Entry> result = entries(map, key, expected);
  for (const Entry& e : result) {
    bool known = false;
    for (const std::string& a : allowed) known |= a == e.name;
    if (!known) error(e, fmt::format("unknown key (allowed: {})", join(allowed)));
  }
  return result;
}

std::string Reader::text(const YAML::Node& node, const std::string& key,
                         const std::string& expected) const {
  if (!node.IsScalar())
    error(node, key, fmt::format("expected {}, got {}", expected, describe(node)));
  return node.Scalar();
}

std::string Reader::text(const Entry& e, const std::string& expected) const {
  if (!e.value.IsScalar())
    error(e, fmt::format("expected {}, got {}", expected, describe(e.value)));
  return e.value.Scalar();
}

double Reader::number(const YAML::Node& node, const YamlPlace& where) const {
  if (!node.IsScalar()) fail(where, fmt::format("expected a number, got {}", describe(node)));
  const auto value = parse_number(node.Scalar());
  if (!value) fail(where, fmt::format("'{}' is not a number", node.Scalar()));
  return *value;
}

uint64_t Reader::whole(const YAML::Node& node, const YamlPlace& where, uint64_t min) const {
  if (!node.IsScalar()) fail(where, fmt::format("expected a number, got {}", describe(node)));
  const std::string& s = node.Scalar();
  uint64_t value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end != s.data() + s.size()) {
    const double d = number(node, where);
    if (d != std::trunc(d)) fail(where, fmt::format("'{}' is not a whole number", s));
    if (d < static_cast<double>(min))
      fail(where, fmt::format("must be at least {}, not {}", min, number_str(d)));
    if (d >= 0x1p64) fail(where, fmt::format("{} is too large", s));
    value = static_cast<uint64_t>(d);
  }
  if (value < min) fail(where, fmt::format("must be at least {}, not {}", min, value));
  return value;
}

int Reader::small_whole(const Entry& e, uint64_t min) const {
  const uint64_t value = whole(e, min);
  if (value > 0x7FFFFFFF) error(e, fmt::format("{} is too large", value));
  return static_cast<int>(value);
}

bool Reader::boolean(const Entry& e) const {
  const std::string s = text(e, "true or false");
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  error(e, fmt::format("'{}' is not true or false", s));
}

std::string buffer_names(const Testbench& tb) {
  std::vector<std::string> names;
  for (const BufferSpec& b : tb.buffers) names.push_back(b.name);
  return names.empty() ? "the file declares no buffers" : fmt::format("buffers: {}", join(names));
}

const BufferSpec& existing_buffer(const Reader& r, const Testbench& tb, const Entry& e) {
  const std::string name = r.text(e, "a buffer's name");
  const BufferSpec* b = tb.buffer(name);
  if (!b) r.error(e, fmt::format("no buffer '{}' ({})", name, buffer_names(tb)));
  return *b;
}

}  // namespace threefold::testbench::detail
