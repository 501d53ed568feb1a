// Testbench files (DESIGN 7): reading every section, the exact error messages with their lines,
// the bytes every fill produces, and the checks against a kernel file's declarations.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <functional>

#include "file/testbench_file.hpp"
#include "frontend/sdk_program.hpp"
#include "support/test_files.hpp"

namespace threefold::testbench {
namespace {

using model::KernelInfo;
using model::KernelParam;
using model::SdkProgram;
using test::temp_dir;
using test::write_file;

// ---- helpers ------------------------------------------------------------------------------------

std::filesystem::path write_tb(const std::string& yaml) { return write_file("tb.yaml", yaml); }

// An error's text with the test folder's path shortened: "<folder>/tb.yaml" -> "tb.yaml", and
// "<folder>/x" -> "DIR/x" elsewhere in the message.
std::string shortened(std::string text) {
  const std::string folder = temp_dir().string() + "/";
  const std::string tb = folder + "tb.yaml";
  if (text.starts_with(tb)) text = "tb.yaml" + text.substr(tb.size());
  for (size_t at; (at = text.find(folder)) != std::string::npos;)
    text.replace(at, folder.size(), "DIR/");
  return text;
}

std::string error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const TestbenchError& e) {
    return shortened(e.what());
  }
  return "<no error>";
}

std::string read_error(const std::string& yaml) {
  const auto path = write_tb(yaml);
  return error_of([&] { read_testbench(path); });
}

std::vector<uint8_t> bytes_of(const std::vector<std::byte>& bytes) {
  std::vector<uint8_t> out;
  for (const std::byte b : bytes) out.push_back(static_cast<uint8_t>(b));
  return out;
}

template <typename T>
std::vector<uint8_t> le(std::initializer_list<T> values) {
  std::vector<uint8_t> out;
  for (const T v : values) {
    uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof(T));  // the test machine is little-endian, as the file says
    for (size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<uint8_t>(bits >> (8 * i)));
  }
  return out;
}

// One buffer read from a file with only that buffer, then filled.
BufferSpec buffer_from(const std::string& entry) {
  const auto tb = read_testbench(write_tb("kernel: k.cl\nbuffers:\n  b: " + entry + "\n"));
  return tb.buffers.at(0);
}
std::vector<uint8_t> fill_of(const std::string& entry) {
  BufferSpec b = buffer_from(entry);
  return bytes_of(fill_buffer(b));
}
std::string fill_error(const std::string& entry) {
  return error_of([&] {
    BufferSpec b = buffer_from(entry);
    fill_buffer(b);
  });
}

// The generator the file format documents, written from its formula.
uint64_t splitmix64(uint64_t& state) {
  state += 0x9E3779B97F4A7C15ull;
  uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
uint64_t uniform_integer(uint64_t& state, uint64_t low, uint64_t high) {
  const uint64_t span = high - low + 1;
  uint64_t draw = splitmix64(state);
  while (draw < (0 - span) % span) draw = splitmix64(state);
  return low + draw % span;
}

// ---- ElementType and encode_value -------------------------------------------------------------

TEST(ElementType, ParsesEveryScalarWithEveryWidth) {
  const std::vector<std::pair<std::string, int>> scalars{
      {"char", 1}, {"uchar", 1}, {"short", 2}, {"ushort", 2}, {"int", 4},
      {"uint", 4}, {"long", 8},  {"ulong", 8}, {"float", 4},  {"double", 8}};
  for (const auto& [name, bytes] : scalars) {
    const auto scalar = ElementType::parse(name);
    ASSERT_TRUE(scalar) << name;
    EXPECT_EQ(scalar->scalar, name);
    EXPECT_EQ(scalar->lanes, 1);
    EXPECT_EQ(scalar->bytes(), bytes);
    EXPECT_EQ(scalar->str(), name);
    for (const int lanes : {2, 3, 4, 8, 16}) {
      const auto vector = ElementType::parse(name + std::to_string(lanes));
      ASSERT_TRUE(vector) << name << lanes;
      EXPECT_EQ(vector->scalar, name);
      EXPECT_EQ(vector->lanes, lanes);
      EXPECT_EQ(vector->scalar_bytes(), bytes);
      EXPECT_EQ(vector->bytes(), bytes * (lanes == 3 ? 4 : lanes));
      EXPECT_EQ(vector->str(), name + std::to_string(lanes));
    }
  }
}

TEST(ElementType, AcceptsTwoWordSpellingsAndRejectsTheRest) {
  EXPECT_EQ(ElementType::parse("unsigned int"), (ElementType{"uint", 1}));
  EXPECT_EQ(ElementType::parse("unsigned char"), (ElementType{"uchar", 1}));
  EXPECT_EQ(ElementType::parse("unsigned short"), (ElementType{"ushort", 1}));
  EXPECT_EQ(ElementType::parse("unsigned long"), (ElementType{"ulong", 1}));
  EXPECT_EQ(ElementType::parse("signed char"), (ElementType{"char", 1}));
  for (const char* bad : {"", "int5", "int1", "int32", "half", "float0", "Int", "int 4", "4",
                          "bool", "struct pair", "unsigned"})
    EXPECT_FALSE(ElementType::parse(bad)) << bad;
}

TEST(ElementType, SignednessAndFloats) {
  for (const char* s : {"char", "short", "int", "long", "float", "double"})
    EXPECT_TRUE(ElementType::parse(s)->is_signed()) << s;
  for (const char* s : {"uchar", "ushort", "uint", "ulong"})
    EXPECT_FALSE(ElementType::parse(s)->is_signed()) << s;
  EXPECT_TRUE(ElementType::parse("float4")->is_float());
  EXPECT_TRUE(ElementType::parse("double")->is_float());
  EXPECT_FALSE(ElementType::parse("int")->is_float());
}

TEST(EncodeValue, LittleEndianBytesPerType) {
  const YamlPlace place{"tb.yaml", 3, "launches[0].args.n"};
  EXPECT_EQ(bytes_of(encode_value({"int", 1}, {-1}, place)), le<int32_t>({-1}));
  EXPECT_EQ(bytes_of(encode_value({"int", 1}, {0x12345678}, place)),
            (std::vector<uint8_t>{0x78, 0x56, 0x34, 0x12}));
  EXPECT_EQ(bytes_of(encode_value({"uchar", 1}, {255}, place)), (std::vector<uint8_t>{0xFF}));
  EXPECT_EQ(bytes_of(encode_value({"char", 1}, {-128}, place)), (std::vector<uint8_t>{0x80}));
  EXPECT_EQ(bytes_of(encode_value({"short", 2}, {-2, 300}, place)), le<int16_t>({-2, 300}));
  EXPECT_EQ(bytes_of(encode_value({"ulong", 1}, {4294967296.0}, place)),
            le<uint64_t>({1ull << 32}));
  EXPECT_EQ(bytes_of(encode_value({"float", 1}, {1.5}, place)),
            (std::vector<uint8_t>{0x00, 0x00, 0xC0, 0x3F}));
  EXPECT_EQ(bytes_of(encode_value({"double", 1}, {-0.25}, place)), le<double>({-0.25}));
  // A 3-vector takes 4 lanes' room, the fourth zero.
  EXPECT_EQ(bytes_of(encode_value({"int", 3}, {1, 2, 3}, place)), le<int32_t>({1, 2, 3, 0}));
}

TEST(EncodeValue, RangeAndLaneErrorsNameThePlace) {
  const YamlPlace place{"tb.yaml", 3, "launches[0].args.n"};
  const auto error = [&](const ElementType& type, std::vector<double> lanes) {
    return error_of([&] { encode_value(type, lanes, place); });
  };
  EXPECT_EQ(error({"uchar", 1}, {300}),
            "tb.yaml:3: launches[0].args.n: 300 does not fit uchar (0 to 255)");
  EXPECT_EQ(error({"uchar", 1}, {-1}),
            "tb.yaml:3: launches[0].args.n: -1 does not fit uchar (0 to 255)");
  EXPECT_EQ(error({"char", 1}, {128}),
            "tb.yaml:3: launches[0].args.n: 128 does not fit char (-128 to 127)");
  EXPECT_EQ(error({"int", 1}, {1.5}),
            "tb.yaml:3: launches[0].args.n: 1.5 is not a whole number (int)");
  EXPECT_EQ(error({"long", 1}, {9223372036854775808.0}),
            "tb.yaml:3: launches[0].args.n: 9223372036854775808 does not fit long "
            "(-9223372036854775808 to 9223372036854775807)");
  EXPECT_EQ(error({"float", 1}, {1e39}), "tb.yaml:3: launches[0].args.n: 1e+39 does not fit float");
  EXPECT_EQ(error({"int", 4}, {1, 2, 3}),
            "tb.yaml:3: launches[0].args.n: int4 takes 4 values, 3 given");
  EXPECT_EQ(error({"int", 1}, {1, 2}),
            "tb.yaml:3: launches[0].args.n: int takes one value, 2 given");
  EXPECT_EQ(error({"short", 2}, {1, 70000}),
            "tb.yaml:3: launches[0].args.n: lane 1: 70000 does not fit short (-32768 to 32767)");
}

// ---- read_testbench: every section --------------------------------------------------------------

const char* const full_file = R"(kernel: ../kernels/sdk/producer.cl
defines: {CONSUMERS: 4, MODE: fast, RATE: 1.50}
include_dirs: [include, /opt/include]
buffers:
  input:  {type: int, count: 64, fill: ramp}
  slope:  {type: float, count: 4, fill: {ramp: {start: 0.5, step: -0.25}}}
  noise:  {type: uint, count: 16, fill: {random: {seed: 7, min: 0, max: 1000}}}
  zeros:  {type: float4, count: 8}
  raw:    {type: uchar, count: 100, fill: {file: data/in.bin}}
  events: {type: int4, fill: {events: stream.dat, fields: [t, x, y, p], limit: 1000}}
  out:    {type: int, count: 64}
  back:   {type: int, count: 32}
host_pipes:
  in_pipe:  {from: input}
  out_pipe: {into: out, count: 48}
io_channels:
  sensor: {from: input}
  display: {into: back}
launches:
  - kernel: producer
    args: {data: input, n: 64}
    global: [64, 2]
    local: [16, 1]
    queue: 1
  - kernel: consumer
    args: [out, -3, {local: 256}, [1, 2.5, 3, 4], in_pipe]
    wait: true
compare: [out, back]
expect: {out: expected_out.bin}
dump: {out: out.csv, back: ../back.bin}
depths: {"ch[2]": 4, link: 1}
)";

TEST(ReadTestbench, RoundTripOfEverySection) {
  const auto path = write_tb(full_file);
  const std::filesystem::path dir = temp_dir();
  const Testbench tb = read_testbench(path);
  EXPECT_EQ(tb.path, path);
  ASSERT_EQ(tb.kernel_files.size(), 1u);
  EXPECT_EQ(tb.kernel_files[0], dir.parent_path() / "kernels/sdk/producer.cl");
  EXPECT_EQ(tb.defines, (std::map<std::string, std::string>{
                            {"CONSUMERS", "4"}, {"MODE", "fast"}, {"RATE", "1.50"}}));
  EXPECT_EQ(tb.include_dirs, (std::vector<std::filesystem::path>{dir / "include", "/opt/include"}));

  ASSERT_EQ(tb.buffers.size(), 8u);
  const BufferSpec& input = tb.buffers[0];
  EXPECT_EQ(input.name, "input");
  EXPECT_EQ(input.type, (ElementType{"int", 1}));
  EXPECT_EQ(input.count, 64u);
  ASSERT_TRUE(std::holds_alternative<RampFill>(input.fill));
  EXPECT_EQ(std::get<RampFill>(input.fill).start, 0);
  EXPECT_EQ(std::get<RampFill>(input.fill).step, 1);
  EXPECT_EQ(input.place.str(), path.string() + ":5: buffers.input");

  const auto& slope = std::get<RampFill>(tb.buffers[1].fill);
  EXPECT_EQ(slope.start, 0.5);
  EXPECT_EQ(slope.step, -0.25);
  const auto& noise = std::get<RandomFill>(tb.buffers[2].fill);
  EXPECT_EQ(noise.seed, 7u);
  EXPECT_EQ(noise.min, 0);
  EXPECT_EQ(noise.max, 1000);
  EXPECT_EQ(tb.buffers[3].type, (ElementType{"float", 4}));
  EXPECT_TRUE(std::holds_alternative<ZeroFill>(tb.buffers[3].fill));
  const auto& raw = std::get<RawFill>(tb.buffers[4].fill);
  EXPECT_EQ(raw.file, dir / "data/in.bin");
  EXPECT_EQ(raw.place.str(), path.string() + ":9: buffers.raw.fill.file");
  const BufferSpec& events = tb.buffers[5];
  EXPECT_FALSE(events.count);
  const auto& event_fill = std::get<EventFill>(events.fill);
  EXPECT_EQ(event_fill.file, dir / "stream.dat");
  EXPECT_EQ(event_fill.fields, (std::vector<std::string>{"t", "x", "y", "p"}));
  EXPECT_EQ(event_fill.limit_events, 1000u);
  EXPECT_EQ(event_fill.place.str(), path.string() + ":10: buffers.events.fill");

  ASSERT_EQ(tb.host_pipes.size(), 2u);
  EXPECT_EQ(tb.host_pipes[0].name, "in_pipe");
  EXPECT_EQ(tb.host_pipes[0].buffer, "input");
  EXPECT_TRUE(tb.host_pipes[0].host_writes);
  EXPECT_FALSE(tb.host_pipes[0].count);
  EXPECT_EQ(tb.host_pipes[1].name, "out_pipe");
  EXPECT_EQ(tb.host_pipes[1].buffer, "out");
  EXPECT_FALSE(tb.host_pipes[1].host_writes);
  EXPECT_EQ(tb.host_pipes[1].count, 48u);
  EXPECT_EQ(tb.host_pipes[1].place.str(), path.string() + ":15: host_pipes.out_pipe");
  ASSERT_EQ(tb.io_channels.size(), 2u);
  EXPECT_EQ(tb.io_channels[0].name, "sensor");
  EXPECT_TRUE(tb.io_channels[0].host_writes);
  EXPECT_EQ(tb.io_channels[1].buffer, "back");
  EXPECT_FALSE(tb.io_channels[1].host_writes);

  ASSERT_EQ(tb.launches.size(), 2u);
  const LaunchSpec& producer = tb.launches[0];
  EXPECT_EQ(producer.kernel, "producer");
  EXPECT_EQ(producer.place.str(), path.string() + ":20: launches[0]");
  EXPECT_EQ(producer.kernel_place.str(), path.string() + ":20: launches[0].kernel");
  EXPECT_EQ(producer.global_place.str(), path.string() + ":22: launches[0].global");
  EXPECT_EQ(producer.local_place.str(), path.string() + ":23: launches[0].local");
  ASSERT_EQ(producer.args.size(), 2u);
  EXPECT_EQ(producer.args[0].param, "data");
  EXPECT_EQ(producer.args[0].kind, ArgValue::Kind::buffer);
  EXPECT_EQ(producer.args[0].buffer, "input");
  EXPECT_EQ(producer.args[1].param, "n");
  EXPECT_EQ(producer.args[1].kind, ArgValue::Kind::scalar);
  EXPECT_EQ(producer.args[1].values, (std::vector<double>{64}));
  EXPECT_EQ(producer.args[1].place.str(), path.string() + ":21: launches[0].args.n");
  EXPECT_EQ(producer.global_size, (std::vector<uint64_t>{64, 2}));
  EXPECT_EQ(producer.local_size, (std::vector<uint64_t>{16, 1}));
  EXPECT_EQ(producer.queue, 1);
  EXPECT_FALSE(producer.wait);
  const LaunchSpec& consumer = tb.launches[1];
  ASSERT_EQ(consumer.args.size(), 5u);
  EXPECT_EQ(consumer.args[0].kind, ArgValue::Kind::buffer);
  EXPECT_EQ(consumer.args[0].param, "");
  EXPECT_EQ(consumer.args[1].kind, ArgValue::Kind::scalar);
  EXPECT_EQ(consumer.args[1].values, (std::vector<double>{-3}));
  EXPECT_EQ(consumer.args[2].kind, ArgValue::Kind::local_bytes);
  EXPECT_EQ(consumer.args[2].local_bytes, 256u);
  EXPECT_EQ(consumer.args[3].kind, ArgValue::Kind::vector);
  EXPECT_EQ(consumer.args[3].values, (std::vector<double>{1, 2.5, 3, 4}));
  EXPECT_EQ(consumer.args[3].place.str(), path.string() + ":26: launches[1].args[3]");
  EXPECT_EQ(consumer.args[4].kind, ArgValue::Kind::host_pipe);
  EXPECT_EQ(consumer.args[4].buffer, "in_pipe");
  EXPECT_TRUE(consumer.global_size.empty());
  EXPECT_TRUE(consumer.local_size.empty());
  EXPECT_EQ(consumer.queue, 0);
  EXPECT_TRUE(consumer.wait);

  EXPECT_TRUE(tb.compare_given);
  EXPECT_EQ(tb.compare, (std::vector<std::string>{"out", "back"}));
  ASSERT_EQ(tb.expected.size(), 1u);
  EXPECT_EQ(tb.expected[0].buffer, "out");
  EXPECT_EQ(tb.expected[0].file, dir / "expected_out.bin");
  ASSERT_EQ(tb.dumps.size(), 2u);
  EXPECT_EQ(tb.dumps[0].buffer, "out");
  EXPECT_EQ(tb.dumps[0].file, dir / "out.csv");
  EXPECT_EQ(tb.dumps[1].buffer, "back");
  EXPECT_EQ(tb.dumps[1].file, dir.parent_path() / "back.bin");
  EXPECT_EQ(tb.depths, (std::map<std::string, int>{{"ch[2]", 4}, {"link", 1}}));
  EXPECT_EQ(tb.buffer("out"), &tb.buffers[6]);
  EXPECT_EQ(tb.buffer("nothing"), nullptr);
}

TEST(ReadTestbench, KernelsListDefinesListAndBareFills) {
  const auto tb = read_testbench(write_tb(R"(kernels: [k.cl]
defines: [A, B=2, C=x=y]
buffers:
  a: {type: short2, count: 2, fill: zeros}
  b: {type: char, count: 2, fill: random}
  c: {type: int, count: 2, fill: {zeros: }}
launches:
  - {kernel: k, args: {}}
)"));
  EXPECT_EQ(tb.kernel_files, (std::vector<std::filesystem::path>{temp_dir() / "k.cl"}));
  EXPECT_EQ(tb.defines, (std::map<std::string, std::string>{{"A", "1"}, {"B", "2"}, {"C", "x=y"}}));
  EXPECT_TRUE(std::holds_alternative<ZeroFill>(tb.buffers[0].fill));
  const auto& random = std::get<RandomFill>(tb.buffers[1].fill);
  EXPECT_EQ(random.seed, 1u);
  EXPECT_EQ(random.min, 0);
  EXPECT_EQ(random.max, 127);  // 255 does not fit char
  EXPECT_TRUE(std::holds_alternative<ZeroFill>(tb.buffers[2].fill));
  ASSERT_EQ(tb.launches.size(), 1u);
  EXPECT_TRUE(tb.launches[0].args.empty());
  EXPECT_FALSE(tb.compare_given);
  EXPECT_TRUE(tb.compare.empty());
}

TEST(ReadTestbench, DefaultCompareHoldsTheBuffersReadBack) {
  const auto tb = read_testbench(write_tb(R"(kernel: k.cl
buffers:
  a: {type: int, count: 4}
  b: {type: int, count: 4}
  c: {type: int, count: 4}
host_pipes:
  p: {into: c}
io_channels:
  q: {into: a}
  r: {from: b}
)"));
  EXPECT_FALSE(tb.compare_given);
  EXPECT_EQ(tb.compare, (std::vector<std::string>{"a", "c"}));
}

// ---- read_testbench: errors -------------------------------------------------------------------

TEST(ReadTestbenchErrors, MissingFileAndSyntaxError) {
  const auto missing = temp_dir() / "tb.yaml";
  EXPECT_EQ(error_of([&] { read_testbench(missing); }),
            "tb.yaml: cannot read: No such file or directory");
  EXPECT_EQ(read_error("kernel: k.cl\nbuffers: {a: {type: int, count: 4}\n"),
            "tb.yaml:3:1: error: end of map flow not found");
  EXPECT_EQ(read_error("kernel: k.cl\ninclude_dirs: [a, b\n"),
            "tb.yaml:3:1: error: end of sequence flow not found");
  EXPECT_EQ(read_error("kernel: k.cl\nbuffers: a: b\n"), "tb.yaml:2:11: error: illegal map value");
}

TEST(ReadTestbenchErrors, TopLevel) {
  EXPECT_EQ(read_error(""), "tb.yaml:1: empty file (a testbench names at least its kernel: FILE)");
  EXPECT_EQ(read_error("- kernel: k.cl\n"),
            "tb.yaml:1: expected a map of sections (kernel, kernels, defines, include_dirs, "
            "c_models, buffers, host_pipes, io_channels, launches, compare, expect, dump, depths), "
            "got a list");
  EXPECT_EQ(read_error("kernel: k.cl\nlaunch:\n  - kernel: k\n"),
            "tb.yaml:2: launch: unknown key (allowed: kernel, kernels, defines, include_dirs, "
            "c_models, buffers, host_pipes, io_channels, launches, compare, expect, dump, depths)");
  EXPECT_EQ(read_error("kernel: k.cl\nkernel: j.cl\n"),
            "tb.yaml:2: kernel: given twice (first on line 1)");
  EXPECT_EQ(read_error("kernel: k.cl\n---\nkernel: j.cl\n"),
            "tb.yaml:3: a testbench file holds one YAML document, this one has more");
}

// yaml-cpp 0.7's LoadAll never returns on this (it allocates until the process dies); the reader
// answers at once (the input is kept in tests/fuzz/regressions/testbench/ as well).
TEST(ReadTestbenchErrors, MalformedYamlThatLoadAllNeverEndsOnIsRefused) {
  EXPECT_EQ(
      read_error("- macro: m\n  condition:\n    (a in (\n\"x\",\n    \"y\"\n    )  )  \n    )"),
      "tb.yaml:4: a testbench file holds one YAML document, this one has more");
}

TEST(ReadTestbenchErrors, CModels) {
  EXPECT_EQ(read_error("kernel: k.cl\nc_models: model.cl\n"),
            "tb.yaml:2: c_models: expected a list of C model files, got 'model.cl'");
  const std::string missing = read_error("kernel: k.cl\nc_models: [no_such_model.cl]\n");
  EXPECT_TRUE(missing.starts_with("tb.yaml:2: c_models[0]: ")) << missing;
  EXPECT_TRUE(missing.ends_with("no_such_model.cl: no such file")) << missing;
}

TEST(ReadTestbenchErrors, KernelFiles) {
  EXPECT_EQ(read_error("defines: {A: 1}\n"),
            "tb.yaml:1: kernel: missing (the kernel file: kernel: FILE)");
  EXPECT_EQ(read_error("kernel: a.cl\nkernels: [b.cl]\n"),
            "tb.yaml:2: kernels: give either kernel or kernels, not both");
  EXPECT_EQ(read_error("kernels: [a.cl, b.cl]\n"),
            "tb.yaml:1: kernels: 2 kernel files given; a testbench takes one kernel file today");
  EXPECT_EQ(read_error("kernels: []\n"), "tb.yaml:1: kernels: an empty list: name the kernel file");
  EXPECT_EQ(read_error("kernel: [a.cl]\n"),
            "tb.yaml:1: kernel: expected a kernel file's path, got a list");
}

TEST(ReadTestbenchErrors, DefinesAndIncludeDirs) {
  EXPECT_EQ(read_error("kernel: k.cl\ndefines: {3X: 1}\n"),
            "tb.yaml:2: defines.3X: '3X' is not a macro name");
  EXPECT_EQ(read_error("kernel: k.cl\ndefines:\n  - A=1\n  - A=2\n"),
            "tb.yaml:4: defines[1]: 'A' is defined twice");
  EXPECT_EQ(read_error("kernel: k.cl\ndefines: {A: [1]}\n"),
            "tb.yaml:2: defines.A: expected a value, got a list");
  EXPECT_EQ(read_error("kernel: k.cl\ndefines: A\n"),
            "tb.yaml:2: defines: expected a map of NAME: VALUE or a list of NAME=VALUE, got 'A'");
  EXPECT_EQ(read_error("kernel: k.cl\ninclude_dirs: inc\n"),
            "tb.yaml:2: include_dirs: expected a list of folders, got 'inc'");
}

TEST(ReadTestbenchErrors, Buffers) {
  const auto error = [](const std::string& buffers) {
    return read_error("kernel: k.cl\nbuffers:\n" + buffers);
  };
  EXPECT_EQ(error("  a: {type: int, cnt: 4}\n"),
            "tb.yaml:3: buffers.a.cnt: unknown key (allowed: type, count, fill)");
  EXPECT_EQ(error("  a: {type: int5, count: 4}\n"),
            "tb.yaml:3: buffers.a.type: 'int5' is not an element type (char uchar short ushort "
            "int uint long ulong float double, optionally with a width 2 3 4 8 16, e.g. float4)");
  EXPECT_EQ(error("  a: {count: 4}\n"),
            "tb.yaml:3: buffers.a.type: missing (the element type, e.g. int or float4)");
  EXPECT_EQ(error("  a: {type: int}\n"),
            "tb.yaml:3: buffers.a.count: missing (the number of elements)");
  EXPECT_EQ(error("  a:\n    type: int\n    count: abc\n"),
            "tb.yaml:5: buffers.a.count: 'abc' is not a number");
  EXPECT_EQ(error("  a: {type: int, count: 1.5}\n"),
            "tb.yaml:3: buffers.a.count: '1.5' is not a whole number");
  EXPECT_EQ(error("  a: {type: int, count: 0}\n"),
            "tb.yaml:3: buffers.a.count: must be at least 1, not 0");
  EXPECT_EQ(error("  a: {type: int, count: -2}\n"),
            "tb.yaml:3: buffers.a.count: must be at least 1, not -2");
  EXPECT_EQ(error("  2a: {type: int, count: 4}\n"),
            "tb.yaml:3: buffers.2a: '2a' is not a buffer name (letters, digits and _, not "
            "starting with a digit)");
  EXPECT_EQ(error("  a: int\n"),
            "tb.yaml:3: buffers.a: expected a map {type, count, fill}, got 'int'");
  EXPECT_EQ(error("  a: {type: int, count: 4}\n  a: {type: int, count: 4}\n"),
            "tb.yaml:4: buffers.a: given twice (first on line 3)");
}

TEST(ReadTestbenchErrors, Fills) {
  const auto error = [](const std::string& fill) {
    return read_error("kernel: k.cl\nbuffers:\n  a: {type: uchar, count: 4, fill: " + fill + "}\n");
  };
  EXPECT_EQ(error("ones"),
            "tb.yaml:3: buffers.a.fill: 'ones' is not a fill (zeros, ramp, random, {file: PATH}, "
            "{events: PATH, fields: [...]})");
  EXPECT_EQ(error("{}"),
            "tb.yaml:3: buffers.a.fill: no fill given (zeros, ramp, random, file, events)");
  EXPECT_EQ(error("{ramp: {start: 0}, random: {seed: 1}}"),
            "tb.yaml:3: buffers.a.fill.random: a buffer has one fill; ramp and random given");
  EXPECT_EQ(error("{ramp: {start: 0}, seed: 2}"),
            "tb.yaml:3: buffers.a.fill.seed: unknown key (allowed: ramp)");
  EXPECT_EQ(error("{ramp: {begin: 0}}"),
            "tb.yaml:3: buffers.a.fill.ramp.begin: unknown key (allowed: start, step)");
  EXPECT_EQ(error("{ramp: {start: 0.5}}"),
            "tb.yaml:3: buffers.a.fill.ramp.start: 0.5 is not a whole number (uchar)");
  EXPECT_EQ(error("{ramp: {start: 256}}"),
            "tb.yaml:3: buffers.a.fill.ramp.start: 256 does not fit uchar (0 to 255)");
  EXPECT_EQ(error("{ramp: {step: 0.5}}"),
            "tb.yaml:3: buffers.a.fill.ramp.step: 0.5 is not a whole number (uchar)");
  EXPECT_EQ(error("{random: {max: 256}}"),
            "tb.yaml:3: buffers.a.fill.random.max: 256 does not fit uchar (0 to 255)");
  EXPECT_EQ(error("{random: {seed: -1}}"),
            "tb.yaml:3: buffers.a.fill.random.seed: must be at least 0, not -1");
  EXPECT_EQ(error("{random: {min: 9, max: 3}}"),
            "tb.yaml:3: buffers.a.fill.random: min 9 is above max 3");
  EXPECT_EQ(error("{file: [a.bin]}"),
            "tb.yaml:3: buffers.a.fill.file: expected a file's path, got a list");
  EXPECT_EQ(error("{zeros: 3}"),
            "tb.yaml:3: buffers.a.fill.zeros: zeros takes no settings, got '3'");
  EXPECT_EQ(
      error("{events: s.txt}"),
      "tb.yaml:3: buffers.a.fill: an events fill needs its fields, e.g. fields: [t, x, y, p]");
  EXPECT_EQ(error("{events: s.txt, fields: [t, q]}"),
            "tb.yaml:3: buffers.a.fill.fields[1]: 'q' is not an event field (t, x, y, p, "
            "polarity01, camera, zero)");
  EXPECT_EQ(error("{events: s.txt, fields: [t], limit: 0}"),
            "tb.yaml:3: buffers.a.fill.limit: must be at least 1, not 0");
  EXPECT_EQ(
      read_error(
          "kernel: k.cl\nbuffers:\n  a: {type: int4, fill: {events: s.txt, fields: [t, x, y]}}\n"),
      "tb.yaml:3: buffers.a.fill.fields: 3 fields for int4 elements; give 4, or make the "
      "buffer's type int to store 3 ints an event");
}

TEST(ReadTestbenchErrors, HostPipesAndIoChannels) {
  const std::string head = "kernel: k.cl\nbuffers:\n  a: {type: int, count: 4}\n";
  EXPECT_EQ(read_error(head + "host_pipes:\n  p: {from: a, into: a}\n"),
            "tb.yaml:5: host_pipes.p.into: give from or into, not both");
  EXPECT_EQ(read_error(head + "host_pipes:\n  p: {count: 2}\n"),
            "tb.yaml:5: host_pipes.p: give from: BUFFER (the host writes the pipe) or into: "
            "BUFFER (the host reads it)");
  EXPECT_EQ(read_error(head + "host_pipes:\n  p: {from: b}\n"),
            "tb.yaml:5: host_pipes.p.from: no buffer 'b' (buffers: a)");
  EXPECT_EQ(read_error(head + "host_pipes:\n  p: {into: a, count: 5}\n"),
            "tb.yaml:5: host_pipes.p.count: 5 values, more than buffer 'a' holds (4)");
  EXPECT_EQ(read_error(head + "host_pipes:\n  p: {into: a, size: 5}\n"),
            "tb.yaml:5: host_pipes.p.size: unknown key (allowed: from, into, count)");
  EXPECT_EQ(read_error(head + "host_pipes:\n  a: {into: a}\n"),
            "tb.yaml:5: host_pipes.a: 'a' is also a buffer's name; give them different names");
  EXPECT_EQ(read_error("kernel: k.cl\nio_channels:\n  s: {from: a}\n"),
            "tb.yaml:3: io_channels.s.from: no buffer 'a' (the file declares no buffers)");
  EXPECT_EQ(read_error(head + "io_channels:\n  s: {}\n"),
            "tb.yaml:5: io_channels.s: give from: BUFFER (the host writes the channel) or into: "
            "BUFFER (the host reads it)");
}

TEST(ReadTestbenchErrors, Launches) {
  const std::string head =
      "kernel: k.cl\nbuffers:\n  a: {type: int, count: 4}\nhost_pipes:\n  p: {from: a}\n"
      "launches:\n";
  const auto error = [&](const std::string& launches) { return read_error(head + launches); };
  EXPECT_EQ(error("  - kernel: producer\n  - kernel: consumer\n    args: {n: abc}\n"),
            "tb.yaml:9: launches[1].args.n: 'abc' is not a number, a buffer or a host pipe "
            "(buffers: a; host pipes: p)");
  EXPECT_EQ(error("  - {kernel: k, args: [a, [1, x]]}\n"),
            "tb.yaml:7: launches[0].args[1][1]: 'x' is not a number");
  EXPECT_EQ(error("  - {kernel: k, args: [{local: 0}]}\n"),
            "tb.yaml:7: launches[0].args[0].local: must be at least 1, not 0");
  EXPECT_EQ(error("  - {kernel: k, args: [{global: 4}]}\n"),
            "tb.yaml:7: launches[0].args[0].global: unknown key (allowed: local)");
  EXPECT_EQ(error("  - {kernel: k, args: [[]]}\n"),
            "tb.yaml:7: launches[0].args[0]: an empty list (a vector argument needs its lanes)");
  EXPECT_EQ(
      error("  - {kernel: k, args: a}\n"),
      "tb.yaml:7: launches[0].args: expected a map of PARAM: VALUE or a list of values, got 'a'");
  EXPECT_EQ(error("  - {args: [a]}\n"),
            "tb.yaml:7: launches[0].kernel: missing (the kernel to launch)");
  EXPECT_EQ(error("  - {kernel: k, globl: [4]}\n"),
            "tb.yaml:7: launches[0].globl: unknown key (allowed: kernel, args, global, local, "
            "queue, wait)");
  EXPECT_EQ(error("  - {kernel: k, local: [4]}\n"),
            "tb.yaml:7: launches[0].local: given without global");
  EXPECT_EQ(error("  - {kernel: k, global: [8], local: [4, 1]}\n"),
            "tb.yaml:7: launches[0].local: 2 sizes, global has 1");
  EXPECT_EQ(error("  - {kernel: k, global: 64}\n"),
            "tb.yaml:7: launches[0].global: expected a list of 1 to 3 sizes, e.g. [64], got '64'");
  EXPECT_EQ(
      error("  - {kernel: k, global: [1, 2, 3, 4]}\n"),
      "tb.yaml:7: launches[0].global: expected a list of 1 to 3 sizes, e.g. [64], got a list");
  EXPECT_EQ(error("  - {kernel: k, global: [0]}\n"),
            "tb.yaml:7: launches[0].global[0]: must be at least 1, not 0");
  EXPECT_EQ(error("  - {kernel: k, wait: maybe}\n"),
            "tb.yaml:7: launches[0].wait: 'maybe' is not true or false");
  EXPECT_EQ(error("  - {kernel: k, queue: -1}\n"),
            "tb.yaml:7: launches[0].queue: must be at least 0, not -1");
  EXPECT_EQ(error("  kernel: k\n"), "tb.yaml:6: launches: expected a list of launches, got a map");
}

TEST(ReadTestbenchErrors, CompareExpectDumpDepths) {
  const std::string head = "kernel: k.cl\nbuffers:\n  a: {type: int, count: 4}\n";
  EXPECT_EQ(read_error(head + "compare: [a, b]\n"),
            "tb.yaml:4: compare[1]: no buffer 'b' (buffers: a)");
  EXPECT_EQ(read_error(head + "compare: [a, a]\n"), "tb.yaml:4: compare[1]: 'a' is listed twice");
  EXPECT_EQ(read_error(head + "expect:\n  b: b.bin\n"),
            "tb.yaml:5: expect.b: no buffer 'b' (buffers: a)");
  EXPECT_EQ(read_error(head + "dump: {a: a.txt}\n"),
            "tb.yaml:4: dump.a: 'a.txt' must end in .bin (raw bytes) or .csv (an element a line)");
  EXPECT_EQ(read_error(head + "depths: {\"ch(2)\": 4}\n"),
            "tb.yaml:4: depths.ch(2): 'ch(2)' is not a channel or a channel element (ch, ch[2])");
  EXPECT_EQ(read_error(head + "depths: {ch: 0}\n"),
            "tb.yaml:4: depths.ch: must be at least 1, not 0");
  const auto tb = read_testbench(write_tb(head + "compare: []\n"));
  EXPECT_TRUE(tb.compare_given);
  EXPECT_TRUE(tb.compare.empty());
}

// ---- fill_buffer ------------------------------------------------------------------------------

TEST(FillBuffer, ZerosIsTheDefault) {
  EXPECT_EQ(fill_of("{type: int3, count: 2}"), std::vector<uint8_t>(32, 0));
}

TEST(FillBuffer, RampEveryLaneAndFloats) {
  EXPECT_EQ(fill_of("{type: int, count: 4, fill: ramp}"), le<int32_t>({0, 1, 2, 3}));
  EXPECT_EQ(fill_of("{type: short2, count: 3, fill: {ramp: {start: 5, step: -2}}}"),
            le<int16_t>({5, 5, 3, 3, 1, 1}));
  EXPECT_EQ(fill_of("{type: float, count: 3, fill: {ramp: {start: 0.5, step: 0.25}}}"),
            le<float>({0.5f, 0.75f, 1.0f}));
  EXPECT_EQ(fill_of("{type: double, count: 2, fill: {ramp: {start: -1, step: 0.1}}}"),
            le<double>({-1.0, -1.0 + 0.1}));
  // A 3-vector's fourth lane stays zero; integer ramps wrap around.
  EXPECT_EQ(fill_of("{type: uchar3, count: 2, fill: {ramp: {start: 255}}}"),
            (std::vector<uint8_t>{255, 255, 255, 0, 0, 0, 0, 0}));
  EXPECT_EQ(fill_of("{type: ulong, count: 2, fill: {ramp: {start: 1, step: -1}}}"),
            le<uint64_t>({1, 0}));
}

TEST(FillBuffer, TheGeneratorIsSplitMix64) {
  // The published splitmix64 outputs for seed 1234567 (Vigna's reference implementation).
  uint64_t state = 1234567;
  for (const uint64_t expected :
       {6457827717110365317ull, 3203168211198807973ull, 9817491932198370423ull,
        4593380528125082431ull, 16408922859458223821ull})
    EXPECT_EQ(splitmix64(state), expected);
  // Over all of uint the span is 2^32: nothing is rejected and the lanes are the draws' low bits.
  EXPECT_EQ(fill_of("{type: uint, count: 3, fill: {random: {seed: 1234567, min: 0, max: "
                    "4294967295}}}"),
            le<uint32_t>({uint32_t(6457827717110365317ull), uint32_t(3203168211198807973ull),
                          uint32_t(9817491932198370423ull)}));
}

TEST(FillBuffer, RandomIntegersAreReproducibleAndInRange) {
  const auto bytes =
      fill_of("{type: int2, count: 50, fill: {random: {seed: 7, min: -5, max: 1000}}}");
  uint64_t state = 7;
  std::vector<int32_t> expected;
  for (int i = 0; i < 100; ++i)
    expected.push_back(int32_t(uniform_integer(state, uint64_t(int64_t{-5}), 1000)));
  ASSERT_EQ(bytes.size(), 400u);
  std::vector<int32_t> lanes(100);
  std::memcpy(lanes.data(), bytes.data(), bytes.size());
  EXPECT_EQ(lanes, expected);
  for (const int32_t v : lanes) {
    EXPECT_GE(v, -5);
    EXPECT_LE(v, 1000);
  }
  EXPECT_EQ(bytes,
            fill_of("{type: int2, count: 50, fill: {random: {seed: 7, min: -5, max: 1000}}}"));
  EXPECT_NE(bytes,
            fill_of("{type: int2, count: 50, fill: {random: {seed: 8, min: -5, max: 1000}}}"));
  // Defaults: seed 1, [0, 255].
  uint64_t one = 1;
  EXPECT_EQ(fill_of("{type: uchar, count: 3, fill: random}"),
            (std::vector<uint8_t>{uint8_t(uniform_integer(one, 0, 255)),
                                  uint8_t(uniform_integer(one, 0, 255)),
                                  uint8_t(uniform_integer(one, 0, 255))}));
}

TEST(FillBuffer, RandomFloatsFollowTheFormula) {
  const auto bytes =
      fill_of("{type: float3, count: 2, fill: {random: {seed: 3, min: -1, max: 2}}}");
  uint64_t state = 3;
  std::vector<float> expected;
  for (int i = 0; i < 6; ++i) {
    if (i == 3) expected.push_back(0.0f);  // the first element's fourth lane
    const double u = double(splitmix64(state) >> 11) * 0x1p-53;
    expected.push_back(float(-1.0 + u * 3.0));
  }
  expected.push_back(0.0f);
  ASSERT_EQ(bytes.size(), 32u);
  std::vector<float> lanes(8);
  std::memcpy(lanes.data(), bytes.data(), bytes.size());
  EXPECT_EQ(lanes, expected);
  const auto doubles =
      fill_of("{type: double, count: 2, fill: {random: {seed: 3, min: 10, max: 20}}}");
  state = 3;
  const double u0 = double(splitmix64(state) >> 11) * 0x1p-53;
  const double u1 = double(splitmix64(state) >> 11) * 0x1p-53;
  EXPECT_EQ(doubles, le<double>({10 + u0 * 10, 10 + u1 * 10}));
}

TEST(FillBuffer, RawFileIsZeroPadded) {
  write_file("in.bin", std::vector<uint8_t>{1, 2, 3, 4, 5, 6});
  EXPECT_EQ(fill_of("{type: ushort, count: 4, fill: {file: in.bin}}"),
            (std::vector<uint8_t>{1, 2, 3, 4, 5, 6, 0, 0}));
  EXPECT_EQ(fill_of("{type: uchar, count: 6, fill: {file: in.bin}}"),
            (std::vector<uint8_t>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(fill_error("{type: ushort, count: 2, fill: {file: in.bin}}"),
            "tb.yaml:3: buffers.b.fill.file: DIR/in.bin holds 6 bytes, more than the buffer's 4 "
            "(2 ushort)");
  EXPECT_EQ(fill_error("{type: ushort, count: 2, fill: {file: none.bin}}"),
            "tb.yaml:3: buffers.b.fill.file: cannot read DIR/none.bin: No such file or directory");
}

// Three events in the text format (t x y p, polarity -1/+1).
void write_events() { write_file("stream.txt", "100 1 2 1\n200 3 4 -1\n300 5 6 1\n"); }

TEST(FillBuffer, EventsIntoVectors) {
  write_events();
  BufferSpec b = buffer_from("{type: int4, fill: {events: stream.txt, fields: [t, x, y, p]}}");
  EXPECT_EQ(bytes_of(fill_buffer(b)), le<int32_t>({100, 1, 2, 1, 200, 3, 4, -1, 300, 5, 6, 1}));
  EXPECT_EQ(b.count, 3u);  // set from the file
  EXPECT_EQ(fill_of("{type: short3, fill: {events: stream.txt, fields: [x, polarity01, zero]}}"),
            le<int16_t>({1, 1, 0, 0, 3, 0, 0, 0, 5, 1, 0, 0}));
  EXPECT_EQ(fill_of("{type: float2, fill: {events: stream.txt, fields: [t, p], limit: 2}}"),
            le<float>({100, 1, 200, -1}));
}

TEST(FillBuffer, EventsIntoScalarsLimitAndCount) {
  write_events();
  BufferSpec b =
      buffer_from("{type: ushort, fill: {events: stream.txt, fields: [x, y], limit: 2}}");
  EXPECT_EQ(bytes_of(fill_buffer(b)), le<uint16_t>({1, 2, 3, 4}));
  EXPECT_EQ(b.count, 4u);  // events * fields
  EXPECT_EQ(fill_of("{type: int, count: 5, fill: {events: stream.txt, fields: [y]}}"),
            le<int32_t>({2, 4, 6, 0, 0}));  // a larger count is zero-padded
  EXPECT_EQ(fill_error("{type: int, count: 5, fill: {events: stream.txt, fields: [x, y]}}"),
            "tb.yaml:3: buffers.b.fill: 3 events need 6 int elements, more than the count 5");
  EXPECT_EQ(fill_error("{type: int2, count: 2, fill: {events: stream.txt, fields: [x, y]}}"),
            "tb.yaml:3: buffers.b.fill: 3 events need 3 int2 elements, more than the count 2");
}

TEST(FillBuffer, EventValuesMustFitTheType) {
  write_events();
  EXPECT_EQ(fill_error("{type: uchar, fill: {events: stream.txt, fields: [t]}}"),
            "tb.yaml:3: buffers.b.fill: event 2: t = 300 does not fit uchar (0 to 255)");
  EXPECT_EQ(fill_error("{type: uint2, fill: {events: stream.txt, fields: [x, p]}}"),
            "tb.yaml:3: buffers.b.fill: event 1: p = -1 does not fit uint (0 to 4294967295)");
}

TEST(FillBuffer, EventCamerasAndBadEventFiles) {
  write_file("stereo.txt", "10 1 1 1 0\n10 2 2 0 1\n");
  EXPECT_EQ(fill_of("{type: char, fill: {events: stereo.txt, fields: [camera, polarity01, p]}}"),
            (std::vector<uint8_t>{0, 1, 1, 1, 0, 0xFF}));
  EXPECT_EQ(fill_error("{type: int, fill: {events: none.txt, fields: [t]}}"),
            "tb.yaml:3: buffers.b.fill: DIR/none.txt: cannot open: No such file or directory");
  write_file("bad.txt", "100 1 2 1\n50 1 2 1\n");
  EXPECT_EQ(fill_error("{type: int, fill: {events: bad.txt, fields: [t]}}"),
            "tb.yaml:3: buffers.b.fill: DIR/bad.txt: line 2: timestamp 50 us after 100 us");
}

// ---- check_against_program --------------------------------------------------------------------

KernelParam pointer(const std::string& name, const std::string& pointee, uint64_t bytes,
                    KernelParam::Kind kind = KernelParam::Kind::global_pointer,
                    const std::string& qualifier = "") {
  KernelParam p;
  p.name = name;
  p.kind = kind;
  const char* space = kind == KernelParam::Kind::local_pointer      ? "__local"
                      : kind == KernelParam::Kind::constant_pointer ? "__constant"
                                                                    : "__global";
  p.type = fmt::format("{} {}{} *", space, qualifier, pointee);
  p.pointee_type = pointee;
  p.pointee_bytes = bytes;
  return p;
}
KernelParam scalar(const std::string& name, const std::string& type, uint64_t bytes) {
  KernelParam p;
  p.name = name;
  p.kind = KernelParam::Kind::scalar;
  p.type = type;
  p.value_bytes = bytes;
  return p;
}
KernelParam pipe(const std::string& name, bool read_only, bool host = true) {
  KernelParam p;
  p.name = name;
  p.kind = KernelParam::Kind::pipe;
  p.type = read_only ? "__read_only pipe int" : "__write_only pipe int";
  p.pointee_type = "int";
  p.pointee_bytes = 4;
  p.host_pipe = host;
  p.read_only_pipe = read_only;
  return p;
}
KernelInfo kernel(const std::string& name, std::vector<KernelParam> params, bool task = true) {
  KernelInfo k;
  k.name = name;
  k.task = task;
  k.params = std::move(params);
  return k;
}

SdkProgram program() {
  SdkProgram p;
  p.source = "/src/kernels/producer.cl";
  p.kernels.push_back(
      kernel("producer",
             {pointer("data", "int", 4, KernelParam::Kind::global_pointer, "const "),
              scalar("n", "const int", 4)},
             false));
  p.kernels.push_back(
      kernel("consumer", {pointer("out", "int", 4), scalar("n", "int", 4),
                          pointer("scratch", "int", 4, KernelParam::Kind::local_pointer)}));
  p.kernels.push_back(
      kernel("vectors", {scalar("v", "float4", 16), scalar("c", "uchar", 1),
                         scalar("u", "unsigned int", 4), pointer("w", "float4", 16)}));
  p.kernels.push_back(kernel("piped", {pipe("in_pipe", true), pipe("out_pipe", false)}));
  KernelInfo grouped = kernel("grouped", {pointer("out", "float", 4)}, false);
  grouped.reqd_work_group_size = std::vector<uint64_t>{16, 1, 1};
  p.kernels.push_back(grouped);
  KernelInfo limited = kernel("limited", {}, false);
  limited.max_work_group_size = 64;
  p.kernels.push_back(limited);
  KernelInfo ticker = kernel("ticker", {});
  ticker.autorun = true;
  p.kernels.push_back(ticker);
  model::ChannelInfo ch;
  ch.name = "ch";
  ch.payload_type = "int";
  ch.payload_bytes = 4;
  ch.extents = {4};
  p.channels.push_back(ch);
  model::ChannelInfo sensor;
  sensor.name = "sensor_in";
  sensor.payload_type = "int";
  sensor.payload_bytes = 4;
  sensor.io = "sensor";
  p.channels.push_back(sensor);
  return p;
}

// Lines 1-8; launches follow from line 9.
const std::string check_head = R"(kernel: producer.cl
buffers:
  input: {type: int, count: 64}
  out: {type: int, count: 64}
  fout: {type: float, count: 64}
  wide: {type: float4, count: 16}
  bytes: {type: uchar, count: 8}
launches:
)";

Testbench checked(const std::string& yaml) {
  Testbench tb = read_testbench(write_tb(yaml));
  check_against_program(tb, program());
  return tb;
}
std::string check_error(const std::string& launches) {
  return error_of([&] { checked(check_head + launches); });
}

TEST(CheckAgainstProgram, ResolvesNamedArgumentsIntoParameterOrder) {
  Testbench tb =
      checked(check_head + R"(  - {kernel: consumer, args: {scratch: {local: 64}, n: 3, out: out}}
  - {kernel: producer, args: [input, 64], global: [64], local: [16]}
  - {kernel: vectors, args: {w: wide, u: 4294967295, c: 255, v: [1, 2.5, -3, 4]}}
)");
  const auto& args = tb.launches[0].args;
  ASSERT_EQ(args.size(), 3u);
  EXPECT_EQ(args[0].param, "out");
  EXPECT_EQ(args[0].buffer, "out");
  EXPECT_EQ(args[1].param, "n");
  EXPECT_EQ(args[1].values, (std::vector<double>{3}));
  EXPECT_EQ(args[1].place.str(), temp_dir().string() + "/tb.yaml:9: launches[0].args.n");
  EXPECT_EQ(args[2].param, "scratch");
  EXPECT_EQ(args[2].local_bytes, 64u);
  EXPECT_EQ(tb.launches[1].args[0].param, "data");  // positional ones get their names too
  EXPECT_EQ(tb.launches[1].args[1].param, "n");
  const auto& vector_args = tb.launches[2].args;
  EXPECT_EQ(vector_args[0].param, "v");
  EXPECT_EQ(vector_args[3].param, "w");
  // Written through a non-const pointer: compared by default; `input` is only read.
  EXPECT_FALSE(tb.compare_given);
  EXPECT_EQ(tb.compare, (std::vector<std::string>{"out", "wide"}));
  // Checking again changes nothing.
  const auto again = tb;
  check_against_program(tb, program());
  EXPECT_EQ(tb.launches[0].args[2].param, again.launches[0].args[2].param);
  EXPECT_EQ(tb.compare, again.compare);
}

TEST(CheckAgainstProgram, KernelsAndArgumentCounts) {
  EXPECT_EQ(check_error("  - {kernel: prod}\n"),
            "tb.yaml:9: launches[0].kernel: no kernel 'prod' in producer.cl (kernels: producer, "
            "consumer, vectors, piped, grouped, limited, ticker)");
  EXPECT_EQ(check_error("  - {kernel: consumer, args: [out, 1, {local: 4}]}\n  - kernel: ticker\n"),
            "tb.yaml:10: launches[1].kernel: kernel ticker is autorun: it starts by itself when "
            "the program is loaded and cannot be launched");
  EXPECT_EQ(
      check_error("  - {kernel: consumer, args: [out, 64]}\n"),
      "tb.yaml:9: launches[0].args: kernel consumer takes 3 arguments (out, n, scratch), 2 given");
  EXPECT_EQ(
      check_error("  - kernel: consumer\n"),
      "tb.yaml:9: launches[0].args: kernel consumer takes 3 arguments (out, n, scratch), 0 given");
  EXPECT_EQ(check_error("  - {kernel: limited, global: [8], args: [1]}\n"),
            "tb.yaml:9: launches[0].args: kernel limited takes no arguments, 1 given");
  EXPECT_EQ(check_error("  - {kernel: consumer, args: {out: out, n: 1}}\n"),
            "tb.yaml:9: launches[0].args: kernel consumer takes 3 arguments (out, n, scratch), 2 "
            "given (missing: scratch)");
  EXPECT_EQ(check_error("  - kernel: consumer\n    args:\n      out: out\n      count: 1\n"),
            "tb.yaml:12: launches[0].args.count: kernel consumer has no parameter 'count' "
            "(parameters: out, n, scratch)");
}

TEST(CheckAgainstProgram, ArgumentKindsAndTypes) {
  EXPECT_EQ(check_error("  - {kernel: consumer, args: [out, out, {local: 64}]}\n"),
            "tb.yaml:9: launches[0].args[1]: parameter 'n' is a scalar (int); give it a number, "
            "not buffer 'out'");
  EXPECT_EQ(check_error("  - {kernel: producer, args: {data: 64, n: 1}, global: [4]}\n"),
            "tb.yaml:9: launches[0].args.data: parameter 'data' is a pointer (__global const int "
            "*); give it a buffer, not 64");
  EXPECT_EQ(
      check_error("  - {kernel: consumer, args: [fout, 1, {local: 64}]}\n"),
      "tb.yaml:9: launches[0].args[0]: buffer 'fout' holds float, parameter 'out' points to int");
  EXPECT_EQ(check_error("  - {kernel: consumer, args: [{local: 64}, 1, {local: 64}]}\n"),
            "tb.yaml:9: launches[0].args[0]: parameter 'out' is a pointer (__global int *); give "
            "it a buffer, not {local: 64}");
  EXPECT_EQ(check_error("  - {kernel: consumer, args: [out, 1, out]}\n"),
            "tb.yaml:9: launches[0].args[2]: parameter 'scratch' is a __local pointer (__local "
            "int *); give it {local: BYTES}, not buffer 'out'");
  EXPECT_EQ(check_error("  - {kernel: consumer, args: [out, 1, {local: 6}]}\n"),
            "tb.yaml:9: launches[0].args[2]: 6 bytes is not a whole number of int (4 bytes)");
  EXPECT_EQ(
      check_error("  - {kernel: vectors, args: [[1, 2, 3, 4], 1, 1, input]}\n"),
      "tb.yaml:9: launches[0].args[3]: buffer 'input' holds int, parameter 'w' points to float4");
  EXPECT_EQ(check_error("  - {kernel: vectors, args: [[1, 2, 3], 1, 1, wide]}\n"),
            "tb.yaml:9: launches[0].args[0]: float4 takes 4 values, 3 given");
  EXPECT_EQ(check_error("  - {kernel: vectors, args: [[1, 2, 3, 4], 300, 1, wide]}\n"),
            "tb.yaml:9: launches[0].args[1]: 300 does not fit uchar (0 to 255)");
  EXPECT_EQ(check_error("  - {kernel: vectors, args: [[1, 2, 3, 4], 1, -1, wide]}\n"),
            "tb.yaml:9: launches[0].args[2]: -1 does not fit uint (0 to 4294967295)");
  EXPECT_EQ(check_error("  - {kernel: consumer, args: [out, 1.5, {local: 64}]}\n"),
            "tb.yaml:9: launches[0].args[1]: 1.5 is not a whole number (int)");
}

TEST(CheckAgainstProgram, HostPipes) {
  const std::string head = R"(kernel: producer.cl
buffers:
  input: {type: int, count: 64}
  out: {type: int, count: 64}
  fout: {type: float, count: 64}
host_pipes:
)";
  const auto error = [&](const std::string& rest) {
    return error_of([&] { checked(head + rest); });
  };
  EXPECT_EQ(error("  in_pipe: {from: input}\n  out_pipe: {into: out}\nlaunches:\n"
                  "  - {kernel: piped, args: [in_pipe, out_pipe]}\n"),
            "<no error>");
  EXPECT_EQ(
      error("  in_pipe: {from: input}\nlaunches:\n  - {kernel: piped, args: [in_pipe, out]}\n"),
      "tb.yaml:9: launches[0].args[1]: parameter 'out_pipe' is a pipe (__write_only pipe "
      "int); give it the name of a host_pipes entry, not buffer 'out'");
  EXPECT_EQ(error("  in_pipe: {from: input}\nlaunches:\n"
                  "  - {kernel: consumer, args: [in_pipe, 1, {local: 4}]}\n"),
            "tb.yaml:9: launches[0].args[0]: parameter 'out' is a pointer (__global int *); give "
            "it a buffer, not host pipe 'in_pipe'");
  EXPECT_EQ(error("  in_pipe: {from: input}\n  out_pipe: {into: out}\n  extra: {from: input}\n"
                  "launches:\n  - {kernel: piped, args: [in_pipe, out_pipe]}\n"),
            "tb.yaml:9: host_pipes.extra: no launch passes this host pipe to a pipe parameter");
  EXPECT_EQ(error("  in_pipe: {into: out}\n  out_pipe: {into: input}\nlaunches:\n"
                  "  - {kernel: piped, args: [in_pipe, out_pipe]}\n"),
            "tb.yaml:7: host_pipes.in_pipe: pipe parameter 'in_pipe' of kernel piped is "
            "__read_only: the kernel reads it, so bind it with from:");
  EXPECT_EQ(error("  in_pipe: {from: input}\n  out_pipe: {from: out}\nlaunches:\n"
                  "  - {kernel: piped, args: [in_pipe, out_pipe]}\n"),
            "tb.yaml:8: host_pipes.out_pipe: pipe parameter 'out_pipe' of kernel piped is "
            "__write_only: the kernel writes it, so bind it with into:");
  EXPECT_EQ(error("  in_pipe: {from: fout}\n  out_pipe: {into: out}\nlaunches:\n"
                  "  - {kernel: piped, args: [in_pipe, out_pipe]}\n"),
            "tb.yaml:7: host_pipes.in_pipe: buffer 'fout' holds float, pipe 'in_pipe' carries int");
  // The default compare takes what the host reads from pipes.
  const auto tb = checked(head +
                          "  in_pipe: {from: input}\n  out_pipe: {into: out}\nlaunches:\n"
                          "  - {kernel: piped, args: [in_pipe, out_pipe]}\n");
  EXPECT_EQ(tb.compare, (std::vector<std::string>{"out"}));
}

TEST(CheckAgainstProgram, NDRangeSizes) {
  EXPECT_EQ(check_error("  - {kernel: consumer, args: [out, 1, {local: 4}], global: [64]}\n"),
            "tb.yaml:9: launches[0].global: kernel consumer is a single-work-item kernel; omit "
            "global and local (or give an NDRange of one work-item)");
  // An NDRange of one work-item is a single-work-item launch (clEnqueueNDRangeKernel's 1x1x1).
  EXPECT_EQ(check_error("  - {kernel: consumer, args: [out, 1, {local: 4}], global: [1]}\n"),
            "<no error>");
  EXPECT_EQ(check_error("  - {kernel: producer, args: [input, 1]}\n"),
            "tb.yaml:9: launches[0]: kernel producer is an NDRange kernel; give its global size "
            "(global: [N])");
  EXPECT_EQ(
      check_error("  - {kernel: producer, args: [input, 1], global: [100], local: [16]}\n"),
      "tb.yaml:9: launches[0].global: global size 100 is not a multiple of the local size 16");
  EXPECT_EQ(
      check_error("  - {kernel: producer, args: [input, 1], global: [64, 10], local: [16, 4]}\n"),
      "tb.yaml:9: launches[0].global: global size 10 is not a multiple of the local size 4 "
      "in dimension 1");
  EXPECT_EQ(
      check_error("  - kernel: grouped\n    args: [fout]\n    global: [64]\n    local: [8]\n"),
      "tb.yaml:12: launches[0].local: local [8] differs from kernel grouped's "
      "reqd_work_group_size(16, 1, 1)");
  EXPECT_EQ(check_error("  - {kernel: grouped, args: [fout], global: [40]}\n"),
            "tb.yaml:9: launches[0].global: global [40] is not a multiple of kernel grouped's "
            "reqd_work_group_size(16, 1, 1)");
  EXPECT_EQ(check_error("  - {kernel: grouped, args: [fout], global: [64, 2], local: [16, 1]}\n"),
            "<no error>");
  EXPECT_EQ(check_error("  - {kernel: limited, global: [128], local: [128]}\n"),
            "tb.yaml:9: launches[0].local: local [128] has 128 work-items, more than kernel "
            "limited's max_work_group_size(64)");
}

TEST(CheckAgainstProgram, IoChannelsAndDepths) {
  const auto error = [](const std::string& rest) {
    return error_of([&] { checked(check_head.substr(0, check_head.rfind("launches:")) + rest); });
  };
  EXPECT_EQ(
      error("io_channels:\n  sensor: {from: input}\ndepths: {ch: 2, \"ch[3]\": 4, sensor_in: 1}\n"),
      "<no error>");
  EXPECT_EQ(error("io_channels:\n  camera: {from: input}\n"),
            "tb.yaml:9: io_channels.camera: no channel in producer.cl is declared io(\"camera\") "
            "(io channels: sensor)");
  EXPECT_EQ(
      error("io_channels:\n  sensor: {from: fout}\n"),
      "tb.yaml:9: io_channels.sensor: buffer 'fout' holds float, channel sensor_in carries int");
  EXPECT_EQ(error("depths:\n  link: 2\n"),
            "tb.yaml:9: depths.link: no channel 'link' in producer.cl (channels: ch, sensor_in)");
  EXPECT_EQ(error("depths:\n  ch[4]: 2\n"),
            "tb.yaml:9: depths.ch[4]: 'ch[4]' is not an element of channel ch (ch[0] to ch[3])");
  EXPECT_EQ(
      error("depths:\n  ch[1][0]: 2\n"),
      "tb.yaml:9: depths.ch[1][0]: 'ch[1][0]' is not an element of channel ch (ch[0] to ch[3])");
}

}  // namespace
}  // namespace threefold::testbench
