// The buffers: section of a testbench file: each buffer's element type, count and fill (the
// format is described in testbench_file.cpp; the fills' bytes in buffer_fill.cpp).
#include <fmt/format.h>

#include <cmath>

#include "file/section_reader.hpp"

namespace threefold::testbench::detail {
namespace {

RampFill read_ramp(const Reader& r, const Entry& e, const ElementType& type) {
  RampFill ramp;
  if (e.value.IsNull()) return ramp;
  for (const Entry& f : r.fields(e.value, e.key, {"start", "step"}, "a map {start: S, step: D}")) {
    const double value = r.number(f);
    if (!type.is_float()) {
      if (f.name == "start") {
        if (const auto problem = detail::lane_problem(type.scalar, value)) r.error(f, *problem);
      } else if (value != std::trunc(value) || std::fabs(value) >= 0x1p63) {
        r.error(f, fmt::format("{} is not a whole number ({})", number_str(value), type.scalar));
      }
    } else if (const auto problem = detail::lane_problem(type.scalar, value)) {
      r.error(f, *problem);
    }
    (f.name == "start" ? ramp.start : ramp.step) = value;
  }
  return ramp;
}

RandomFill read_random(const Reader& r, const Entry& e, const ElementType& type) {
  RandomFill random;
  if (type.scalar == "char") random.max = 127;
  if (e.value.IsNull()) return random;
  for (const Entry& f :
       r.fields(e.value, e.key, {"seed", "min", "max"}, "a map {seed: N, min: A, max: B}")) {
    if (f.name == "seed") {
      random.seed = r.whole(f, 0);
      continue;
    }
    const double value = r.number(f);
    if (const auto problem = detail::lane_problem(type.scalar, value)) r.error(f, *problem);
    (f.name == "min" ? random.min : random.max) = value;
  }
  if (random.min > random.max)
    r.error(e,
            fmt::format("min {} is above max {}", number_str(random.min), number_str(random.max)));
  return random;
}

EventFill read_events(const Reader& r, const Entry& fill, const std::vector<Entry>& keys,
                      const ElementType& type) {
  static const std::vector<std::string> known{"t", "x", "y", "p", "polarity01", "camera", "zero"};
  EventFill events;
  events.place = r.place(fill);
  const Entry* fields = nullptr;
  for (const Entry& k : keys) {
    if (k.name == "events") events.file = r.resolve(r.text(k, "an event file's path"));
    if (k.name == "limit") events.limit_events = r.whole(k, 1);
    if (k.name == "fields") fields = &k;
  }
  if (!fields) r.error(fill, "an events fill needs its fields, e.g. fields: [t, x, y, p]");
  if (!fields->value.IsSequence() || fields->value.size() == 0)
    r.error(*fields, fmt::format("expected a list of fields ({}), got {}", join(known),
                                 describe(fields->value)));
  for (size_t i = 0; i < fields->value.size(); ++i) {
    const std::string key = fmt::format("{}[{}]", fields->key, i);
    const std::string name = r.text(fields->value[i], key, "a field's name");
    bool ok = false;
    for (const std::string& k : known) ok |= k == name;
    if (!ok)
      r.error(fields->value[i], key,
              fmt::format("'{}' is not an event field ({})", name, join(known)));
    events.fields.push_back(name);
  }
  const size_t n = events.fields.size();
  if (type.lanes != 1 && n != static_cast<size_t>(type.lanes)) {
    r.error(*fields,
            fmt::format("{} field{} for {} elements; give {}, or make the buffer's type "
                        "{} to store {} {}s an event",
                        n, n == 1 ? "" : "s", type.str(), type.lanes, type.scalar, n, type.scalar));
  }
  return events;
}

BufferFill read_fill(const Reader& r, const Entry& e, const ElementType& type) {
  static const std::vector<std::string> kinds{"zeros", "ramp", "random", "file", "events"};
  if (e.value.IsScalar()) {
    const std::string& s = e.value.Scalar();
    if (s == "zeros") return ZeroFill{};
    if (s == "ramp") return RampFill{};
    if (s == "random") return read_random(r, Entry{s, e.key + ".random", e.key_node, {}}, type);
    r.error(e, fmt::format("'{}' is not a fill (zeros, ramp, random, {{file: PATH}}, "
                           "{{events: PATH, fields: [...]}})",
                           s));
  }
  const std::vector<Entry> keys = r.entries(e.value, e.key, "a fill: zeros, ramp, random or a map");
  const Entry* kind = nullptr;
  for (const Entry& k : keys) {
    bool is_kind = false;
    for (const std::string& name : kinds) is_kind |= k.name == name;
    if (!is_kind) continue;
    if (kind) r.error(k, fmt::format("a buffer has one fill; {} and {} given", kind->name, k.name));
    kind = &k;
  }
  if (!kind) r.error(e, fmt::format("no fill given ({})", join(kinds)));
  std::vector<std::string> allowed{kind->name};
  if (kind->name == "events") allowed = {"events", "fields", "limit"};
  r.fields(e.value, e.key, allowed, "a map");
  if (kind->name == "zeros") {
    if (!kind->value.IsNull() && !(kind->value.IsMap() && kind->value.size() == 0))
      r.error(*kind, fmt::format("zeros takes no settings, got {}", describe(kind->value)));
    return ZeroFill{};
  }
  if (kind->name == "ramp") return read_ramp(r, *kind, type);
  if (kind->name == "random") return read_random(r, *kind, type);
  if (kind->name == "file")
    return RawFill{r.resolve(r.text(*kind, "a file's path")), r.place(*kind)};
  return read_events(r, e, keys, type);
}

}  // namespace

void read_buffers(const Reader& r, const Entry& section, Testbench& tb) {
  for (const Entry& e : r.entries(section.value, section.key, "a map of buffer names")) {
    if (!is_identifier(e.name))
      r.error(e, fmt::format("'{}' is not a buffer name (letters, digits and _, not starting "
                             "with a digit)",
                             e.name));
    BufferSpec b;
    b.name = e.name;
    b.place = r.place(e);
    const auto entry =
        r.fields(e.value, e.key, {"type", "count", "fill"}, "a map {type, count, fill}");
    const Entry* type = find(entry, "type");
    if (!type)
      fail(YamlPlace{r.file(), b.place.line, e.key + ".type"},
           "missing (the element type, e.g. int or float4)");
    const std::string spelling = r.text(*type, "an element type");
    const auto parsed = ElementType::parse(spelling);
    if (!parsed) {
      r.error(*type, fmt::format("'{}' is not an element type (char uchar short ushort int uint "
                                 "long ulong float double, optionally with a width 2 3 4 8 16, "
                                 "e.g. float4)",
                                 spelling));
    }
    b.type = *parsed;
    if (const Entry* fill = find(entry, "fill")) b.fill = read_fill(r, *fill, b.type);
    if (const Entry* count = find(entry, "count")) b.count = r.whole(*count, 1);
    if (!b.count && !std::holds_alternative<EventFill>(b.fill))
      fail(YamlPlace{r.file(), b.place.line, e.key + ".count"}, "missing (the number of elements)");
    tb.buffers.push_back(std::move(b));
  }
}

}  // namespace threefold::testbench::detail
