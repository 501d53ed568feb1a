// Reads testbench files (DESIGN 7). The format, in full (testbench/README_testbench_files.md
// says the same with examples):
//
//   kernel: FILE                 the kernel file; or `kernels: [FILE]` (one file today)
//   defines: {NAME: VALUE, ...}  -D NAME=VALUE, values kept as written; or a list [A, B=2]
//                                (a bare NAME, or an empty value, defines NAME as 1)
//   include_dirs: [DIR, ...]
//   c_models: [FILE, ...]        OpenCL C files defining HDL library functions the kernel only
//                                declares (their C models), compiled before the kernel file
//   buffers:                     NAME: {type: T, count: N, fill: F}; NAME a C identifier;
//                                T char uchar short ushort int uint long ulong float double,
//                                optionally with a width 2 3 4 8 16 (a 3-vector takes 4 lanes);
//                                count >= 1, required except for an events fill.
//       fill: zeros                           (the default)
//       fill: ramp  | {ramp: {start: S, step: D}}      element i, every lane: S + i * D
//                                             (defaults 0 and 1; integer lanes wrap around)
//       fill: random | {random: {seed: N, min: A, max: B}}   (defaults 1, 0, 255 (127 for char))
//       fill: {file: PATH}                    raw bytes, zero-padded; longer than the buffer: error
//       fill: {events: PATH, fields: [F, ...], limit: N}   an event file, one lane per field:
//                                             t x y p polarity01 camera zero; as many fields as
//                                             the type's lanes, or a scalar type (then `fields`
//                                             elements per event); the count defaults to what
//                                             the events need
//   host_pipes:                  ARG: {from: BUFFER} (host writes the pipe)
//                                ARG: {into: BUFFER, count: N} (host reads N values; default the
//                                buffer's count); `count` is allowed with `from` too
//   io_channels:                 NAME: {from: BUFFER} | {into: BUFFER, count: N}, io("NAME")
//   launches:                    a list of {kernel: K, args: A, global: [..], local: [..],
//                                queue: N, wait: BOOL}
//       args: {PARAM: VALUE, ...} or [VALUE, ...]; a VALUE is a buffer's name, a host_pipes
//             entry's name, a number, a list of numbers (a vector) or {local: BYTES}
//       global/local: 1 to 3 sizes; no global: a single-work-item launch; local needs global
//   compare: [BUFFER, ...]       default: the buffers bound with `into:` or passed to non-const
//                                global pointers
//   expect: {BUFFER: FILE}       raw bytes the buffer must equal after the run
//   dump: {BUFFER: FILE}         FILE ends in .bin (raw bytes) or .csv (an element a line)
//   depths: {CHANNEL: N}         "ch" or "ch[2]", N >= 1
//
// Paths are relative to the testbench file's folder. Unknown keys are errors, and every error
// reads "FILE:LINE: KEY: what is wrong".
#include "file/testbench_file.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>

#include "file/section_reader.hpp"

namespace threefold::testbench {

using detail::buffer_names;
using detail::describe;
using detail::Entry;
using detail::existing_buffer;
using detail::fail;
using detail::find;
using detail::is_identifier;
using detail::join;
using detail::parse_number;
using detail::read_buffers;
using detail::Reader;

std::string YamlPlace::str() const {
  std::string text = file.string();
  if (line > 0) text += fmt::format(":{}", line);
  if (!key.empty()) text += fmt::format(": {}", key);
  return text;
}

model::SdkSource Testbench::source() const {
  return {kernel_files.front(), defines, include_dirs, c_models};
}

const BufferSpec* Testbench::buffer(const std::string& name) const {
  for (const BufferSpec& b : buffers)
    if (b.name == name) return &b;
  return nullptr;
}

namespace {

// ---- kernel files, defines, include folders ----------------------------------------------------

void read_kernel_files(const Reader& r, const YAML::Node& root, const std::vector<Entry>& top,
                       Testbench& tb) {
  const Entry* one = find(top, "kernel");
  const Entry* many = find(top, "kernels");
  if (one && many) r.error(*many, "give either kernel or kernels, not both");
  if (one) {
    tb.kernel_files.push_back(r.resolve(r.text(*one, "a kernel file's path")));
    return;
  }
  if (!many) r.error(root, "kernel", "missing (the kernel file: kernel: FILE)");
  if (!many->value.IsSequence())
    r.error(*many, fmt::format("expected a list of kernel files, got {}", describe(many->value)));
  if (many->value.size() == 0) r.error(*many, "an empty list: name the kernel file");
  if (many->value.size() > 1)
    r.error(*many, fmt::format("{} kernel files given; a testbench takes one kernel file today",
                               many->value.size()));
  tb.kernel_files.push_back(
      r.resolve(r.text(many->value[0], many->key + "[0]", "a kernel file's path")));
}

void add_define(const YamlPlace& where, const std::string& name, const std::string& value,
                Testbench& tb) {
  if (!is_identifier(name)) fail(where, fmt::format("'{}' is not a macro name", name));
  if (!tb.defines.emplace(name, value).second)
    fail(where, fmt::format("'{}' is defined twice", name));
}

void read_defines(const Reader& r, const Entry& section, Testbench& tb) {
  if (section.value.IsSequence()) {
    for (size_t i = 0; i < section.value.size(); ++i) {
      const std::string key = fmt::format("{}[{}]", section.key, i);
      const std::string item = r.text(section.value[i], key, "NAME or NAME=VALUE");
      const size_t eq = item.find('=');
      add_define(r.place(section.value[i], key), item.substr(0, eq),
                 eq == std::string::npos ? "1" : item.substr(eq + 1), tb);
    }
    return;
  }
  for (const Entry& e :
       r.entries(section.value, section.key, "a map of NAME: VALUE or a list of NAME=VALUE")) {
    if (!e.value.IsNull() && !e.value.IsScalar())
      r.error(e, fmt::format("expected a value, got {}", describe(e.value)));
    add_define(r.place(e), e.name, e.value.IsNull() ? "1" : e.value.Scalar(), tb);
  }
}

void read_include_dirs(const Reader& r, const Entry& section, Testbench& tb) {
  if (!section.value.IsSequence())
    r.error(section, fmt::format("expected a list of folders, got {}", describe(section.value)));
  for (size_t i = 0; i < section.value.size(); ++i) {
    tb.include_dirs.push_back(r.resolve(
        r.text(section.value[i], fmt::format("{}[{}]", section.key, i), "a folder's path")));
  }
}

void read_c_models(const Reader& r, const Entry& section, Testbench& tb) {
  if (!section.value.IsSequence())
    r.error(section,
            fmt::format("expected a list of C model files, got {}", describe(section.value)));
  for (size_t i = 0; i < section.value.size(); ++i) {
    const std::string key = fmt::format("{}[{}]", section.key, i);
    const std::filesystem::path file =
        r.resolve(r.text(section.value[i], key, "a C model file's path"));
    if (!std::filesystem::is_regular_file(file))
      fail(r.place(section.value[i], key), fmt::format("{}: no such file", file.string()));
    tb.c_models.push_back(file);
  }
}

// ---- host pipes and io channels --------------------------------------------------------------

std::vector<StreamBinding> read_bindings(const Reader& r, const Entry& section, const Testbench& tb,
                                         bool host_pipes) {
  std::vector<StreamBinding> bindings;
  for (const Entry& e : r.entries(section.value, section.key,
                                  host_pipes ? "a map of pipe arguments" : "a map of io names")) {
    StreamBinding b;
    b.name = e.name;
    b.place = r.place(e);
    if (host_pipes && tb.buffer(e.name))
      r.error(e, fmt::format("'{}' is also a buffer's name; give them different names", e.name));
    const auto keys = r.fields(e.value, e.key, {"from", "into", "count"},
                               "a map {from: BUFFER} or {into: BUFFER, count: N}");
    const Entry* from = find(keys, "from");
    const Entry* into = find(keys, "into");
    if (from && into) r.error(*into, "give from or into, not both");
    if (!from && !into) {
      r.error(e, host_pipes ? "give from: BUFFER (the host writes the pipe) or into: BUFFER "
                              "(the host reads it)"
                            : "give from: BUFFER (the host writes the channel) or into: BUFFER "
                              "(the host reads it)");
    }
    const BufferSpec& buffer = existing_buffer(r, tb, from ? *from : *into);
    b.buffer = buffer.name;
    b.host_writes = from != nullptr;
    if (const Entry* count = find(keys, "count")) {
      b.count = r.whole(*count, 1);
      if (buffer.count && *b.count > *buffer.count)
        r.error(*count, fmt::format("{} values, more than buffer '{}' holds ({})", *b.count,
                                    buffer.name, *buffer.count));
    }
    bindings.push_back(std::move(b));
  }
  return bindings;
}

// ---- launches ---------------------------------------------------------------------------------

std::string host_pipe_names(const Testbench& tb) {
  std::vector<std::string> names;
  for (const StreamBinding& p : tb.host_pipes) names.push_back(p.name);
  return names.empty() ? "no host pipes" : "host pipes: " + join(names);
}

ArgValue read_arg(const Reader& r, const YAML::Node& node, const YamlPlace& where,
                  const Testbench& tb) {
  ArgValue arg;
  arg.place = where;
  if (node.IsScalar()) {
    const std::string& s = node.Scalar();
    if (tb.buffer(s)) {
      arg.kind = ArgValue::Kind::buffer;
      arg.buffer = s;
      return arg;
    }
    for (const StreamBinding& p : tb.host_pipes) {
      if (p.name == s) {
        arg.kind = ArgValue::Kind::host_pipe;
        arg.buffer = s;
        return arg;
      }
    }
    const auto value = parse_number(s);
    if (!value)
      fail(where, fmt::format("'{}' is not a number, a buffer or a host pipe ({}; {})", s,
                              buffer_names(tb), host_pipe_names(tb)));
    arg.kind = ArgValue::Kind::scalar;
    arg.values = {*value};
    return arg;
  }
  if (node.IsSequence()) {
    if (node.size() == 0) fail(where, "an empty list (a vector argument needs its lanes)");
    arg.kind = ArgValue::Kind::vector;
    for (size_t i = 0; i < node.size(); ++i) {
      YamlPlace lane = r.place(node[i], fmt::format("{}[{}]", where.key, i));
      if (lane.line == 0) lane.line = where.line;
      arg.values.push_back(r.number(node[i], lane));
    }
    return arg;
  }
  if (node.IsMap()) {
    for (const Entry& e : r.fields(node, where.key, {"local"}, "a map {local: BYTES}")) {
      arg.kind = ArgValue::Kind::local_bytes;
      arg.local_bytes = r.whole(e, 1);
    }
    if (arg.kind != ArgValue::Kind::local_bytes)
      fail(where, "expected {local: BYTES}, got an empty map");
    return arg;
  }
  fail(where, "no value");
}

std::vector<uint64_t> read_sizes(const Reader& r, const Entry& e) {
  if (!e.value.IsSequence() || e.value.size() == 0 || e.value.size() > 3)
    r.error(e,
            fmt::format("expected a list of 1 to 3 sizes, e.g. [64], got {}", describe(e.value)));
  std::vector<uint64_t> sizes;
  for (size_t i = 0; i < e.value.size(); ++i) {
    YamlPlace where = r.place(e.value[i], fmt::format("{}[{}]", e.key, i));
    sizes.push_back(r.whole(e.value[i], where, 1));
  }
  return sizes;
}

LaunchSpec read_launch(const Reader& r, const YAML::Node& node, const std::string& key,
                       const Testbench& tb) {
  LaunchSpec launch;
  launch.place = r.place(node, key);
  const auto keys = r.fields(node, key, {"kernel", "args", "global", "local", "queue", "wait"},
                             "a map {kernel, args, global, local, queue, wait}");
  launch.kernel_place = launch.args_place = launch.global_place = launch.local_place = launch.place;
  launch.kernel_place.key = key + ".kernel";
  launch.args_place.key = key + ".args";
  launch.global_place.key = key + ".global";
  launch.local_place.key = key + ".local";
  const Entry* kernel = find(keys, "kernel");
  if (!kernel) fail(launch.kernel_place, "missing (the kernel to launch)");
  launch.kernel = r.text(*kernel, "a kernel's name");
  launch.kernel_place = r.place(*kernel);
  if (const Entry* args = find(keys, "args")) {
    launch.args_place = r.place(*args);
    if (args->value.IsSequence()) {
      for (size_t i = 0; i < args->value.size(); ++i) {
        YamlPlace where = r.place(args->value[i], fmt::format("{}[{}]", args->key, i));
        if (where.line == 0) where.line = launch.args_place.line;
        launch.args.push_back(read_arg(r, args->value[i], where, tb));
      }
    } else if (args->value.IsMap()) {
      for (const Entry& a : r.entries(args->value, args->key, "a map")) {
        launch.args.push_back(read_arg(r, a.value, r.place(a), tb));
        launch.args.back().param = a.name;
      }
    } else if (!args->value.IsNull()) {
      r.error(*args, fmt::format("expected a map of PARAM: VALUE or a list of values, got {}",
                                 describe(args->value)));
    }
  }
  if (const Entry* global = find(keys, "global")) {
    launch.global_place = r.place(*global);
    launch.global_size = read_sizes(r, *global);
  }
  if (const Entry* local = find(keys, "local")) {
    launch.local_place = r.place(*local);
    launch.local_size = read_sizes(r, *local);
    if (launch.global_size.empty()) r.error(*local, "given without global");
    if (launch.local_size.size() != launch.global_size.size())
      r.error(*local, fmt::format("{} sizes, global has {}", launch.local_size.size(),
                                  launch.global_size.size()));
  }
  if (const Entry* queue = find(keys, "queue")) launch.queue = r.small_whole(*queue, 0);
  if (const Entry* wait = find(keys, "wait")) launch.wait = r.boolean(*wait);
  return launch;
}

void read_launches(const Reader& r, const Entry& section, Testbench& tb) {
  if (!section.value.IsSequence())
    r.error(section, fmt::format("expected a list of launches, got {}", describe(section.value)));
  for (size_t i = 0; i < section.value.size(); ++i)
    tb.launches.push_back(
        read_launch(r, section.value[i], fmt::format("{}[{}]", section.key, i), tb));
}

// ---- compare, expect, dump, depths ------------------------------------------------------------

void read_compare(const Reader& r, const Entry& section, Testbench& tb) {
  tb.compare_given = true;
  if (section.value.IsNull()) return;
  if (!section.value.IsSequence())
    r.error(section, fmt::format("expected a list of buffers, got {}", describe(section.value)));
  for (size_t i = 0; i < section.value.size(); ++i) {
    const std::string key = fmt::format("{}[{}]", section.key, i);
    const std::string name = r.text(section.value[i], key, "a buffer's name");
    if (!tb.buffer(name))
      r.error(section.value[i], key, fmt::format("no buffer '{}' ({})", name, buffer_names(tb)));
    for (const std::string& c : tb.compare)
      if (c == name) r.error(section.value[i], key, fmt::format("'{}' is listed twice", name));
    tb.compare.push_back(name);
  }
}

void read_files(const Reader& r, const Entry& section, Testbench& tb, bool dumps) {
  for (const Entry& e : r.entries(section.value, section.key, "a map of BUFFER: FILE")) {
    if (!tb.buffer(e.name))
      r.error(e, fmt::format("no buffer '{}' ({})", e.name, buffer_names(tb)));
    const std::string written = r.text(e, "a file's path");
    const std::filesystem::path file = r.resolve(written);
    if (dumps) {
      const auto ext = file.extension();
      if (ext != ".bin" && ext != ".csv")
        r.error(e, fmt::format("'{}' must end in .bin (raw bytes) or .csv (an element a line)",
                               written));
      tb.dumps.push_back(DumpSpec{e.name, file, r.place(e)});
    } else {
      tb.expected.push_back(ExpectedFile{e.name, file, r.place(e)});
    }
  }
}

// "ch", "ch[2]", "ch[1][3]"
bool is_channel_element(const std::string& name) {
  const size_t bracket = name.find('[');
  if (!is_identifier(name.substr(0, bracket))) return false;
  size_t i = bracket;
  while (i != std::string::npos && i < name.size()) {
    if (name[i] != '[') return false;
    size_t j = i + 1;
    while (j < name.size() && name[j] >= '0' && name[j] <= '9') ++j;
    if (j == i + 1 || j >= name.size() || name[j] != ']') return false;
    i = j + 1;
  }
  return true;
}

void read_depths(const Reader& r, const Entry& section, Testbench& tb) {
  for (const Entry& e : r.entries(section.value, section.key, "a map of CHANNEL: DEPTH")) {
    if (!is_channel_element(e.name))
      r.error(e, fmt::format("'{}' is not a channel or a channel element (ch, ch[2])", e.name));
    tb.depths[e.name] = r.small_whole(e, 1);
    tb.depth_places[e.name] = r.place(e);
  }
}

Testbench read_document(const Reader& r, const YAML::Node& root) {
  static const std::vector<std::string> sections{
      "kernel",      "kernels",  "defines", "include_dirs", "c_models", "buffers", "host_pipes",
      "io_channels", "launches", "compare", "expect",       "dump",     "depths"};
  Testbench tb;
  tb.path = r.file();
  if (!root.IsMap())
    r.error(root, "",
            fmt::format("expected a map of sections ({}), got {}", join(sections), describe(root)));
  const std::vector<Entry> top = r.fields(root, "", sections, "a map of sections");
  read_kernel_files(r, root, top, tb);
  // Sections whose value is empty (`buffers:` with everything commented out) are empty.
  const auto section = [&](const char* name) -> const Entry* {
    const Entry* e = find(top, name);
    return e && !e->value.IsNull() ? e : nullptr;
  };
  if (const Entry* e = section("defines")) read_defines(r, *e, tb);
  if (const Entry* e = section("include_dirs")) read_include_dirs(r, *e, tb);
  if (const Entry* e = section("c_models")) read_c_models(r, *e, tb);
  if (const Entry* e = section("buffers")) read_buffers(r, *e, tb);
  if (const Entry* e = section("host_pipes")) tb.host_pipes = read_bindings(r, *e, tb, true);
  if (const Entry* e = section("io_channels")) tb.io_channels = read_bindings(r, *e, tb, false);
  if (const Entry* e = section("launches")) read_launches(r, *e, tb);
  if (const Entry* e = find(top, "compare")) read_compare(r, *e, tb);
  if (const Entry* e = section("expect")) read_files(r, *e, tb, false);
  if (const Entry* e = section("dump")) read_files(r, *e, tb, true);
  if (const Entry* e = section("depths")) read_depths(r, *e, tb);
  if (!tb.compare_given) {
    for (const BufferSpec& b : tb.buffers) {
      bool read_back = false;
      for (const auto* bindings : {&tb.host_pipes, &tb.io_channels})
        for (const StreamBinding& s : *bindings) read_back |= !s.host_writes && s.buffer == b.name;
      if (read_back) tb.compare.push_back(b.name);
    }
  }
  return tb;
}

}  // namespace

Testbench read_testbench(const std::filesystem::path& path) {
  const YAML::Node document = detail::load_single_document(
      path, "a testbench names at least its kernel: FILE", "a testbench");
  return read_document(detail::Reader(path), document);
}

}  // namespace threefold::testbench
