#pragma once
// Testbench files (DESIGN 7): how to drive users' kernels without writing C++. A YAML file names
// the kernel files, defines and include folders; the buffers (element type, count, contents);
// the launches (kernel, arguments, NDRange sizes, queue, waits); host pipes and io channels
// bound to buffers; what to compare across builds and against expected files; what to dump.
// Paths in the file are relative to the file's folder. Every mistake is a TestbenchError naming
// the file, line and key.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "frontend/sdk_frontend.hpp"

namespace threefold::model {
struct SdkProgram;
}

namespace threefold::testbench {

// "tb.yaml:12: launches[1].args.n: ..." - what() is ready to print.
class TestbenchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where a value came from in the file, for later errors (e.g. a buffer too small at run time).
struct YamlPlace {
  std::filesystem::path file;
  int line = 0;             // 1-based
  std::string key;          // "buffers.out.count", "launches[0].args[2]"
  std::string str() const;  // "tb.yaml:12: buffers.out.count"
};

// An OpenCL C scalar or vector element type: char uchar short ushort int uint long ulong float
// double, with an optional vector width 2 3 4 8 16 ("float4"). A 3-vector takes 4 lanes' room,
// as in OpenCL C.
struct ElementType {
  std::string scalar;  // "int", "float", ...
  int lanes = 1;
  int scalar_bytes() const;
  int bytes() const;        // with the 3-vector rule
  std::string str() const;  // "float4"
  bool is_float() const;
  bool is_signed() const;
  // Also accepts the spellings "unsigned char", "unsigned short", "unsigned int", "unsigned long"
  // and "signed char" (canonicalised to uchar ... char).
  static std::optional<ElementType> parse(const std::string& spelling);
  friend bool operator==(const ElementType&, const ElementType&) = default;
};

// An event file packed into records: for each event, `fields` in order, each one element lane
// of the buffer's scalar type, e.g. [t, x, y, p] into int4 or 4 ints per event.
// Fields: t (microseconds), x, y, p (+1/-1), polarity01 (0/1), camera (0 left, 1 right), zero.
struct EventFill {
  std::filesystem::path file;  // absolute
  std::vector<std::string> fields;
  std::optional<uint64_t> limit_events;  // first N events only
  YamlPlace place;  // the fill ("buffers.events.fill"), for errors while reading the file
};
struct ZeroFill {};
// Element i, every lane: start + i * step.
struct RampFill {
  double start = 0, step = 1;
};
// Uniform in [min, max] for integer types, [min, max) for floats; splitmix64 (buffer_fill.cpp).
struct RandomFill {
  uint64_t seed = 1;
  double min = 0, max = 255;
};
// The bytes of a file, zero-padded to the buffer's size.
struct RawFill {
  std::filesystem::path file;  // absolute
  YamlPlace place;  // the fill ("buffers.raw.fill.file"), for errors while reading the file
};
using BufferFill = std::variant<ZeroFill, RampFill, RandomFill, RawFill, EventFill>;

struct BufferSpec {
  std::string name;
  ElementType type;
  // Elements; for an event fill without a count, computed from the file when it is read.
  std::optional<uint64_t> count;
  BufferFill fill = ZeroFill{};
  YamlPlace place;
};

// A kernel argument as written: a buffer's name, a number, a vector of numbers, or a channel
// (a host pipe argument is bound by the host_pipes section, so its argument is its pipe's name).
struct ArgValue {
  enum class Kind { buffer, scalar, vector, local_bytes, host_pipe } kind{};
  std::string buffer;          // buffer / host_pipe: the name
  std::vector<double> values;  // scalar: one, vector: lanes (converted to the parameter's type)
  uint64_t local_bytes = 0;    // a __local pointer argument: {local: BYTES}
  YamlPlace place;
  // The parameter's name: as written for arguments given by name, empty for arguments given by
  // position until check_against_program resolves them (then every argument has it).
  std::string param;
};

struct LaunchSpec {
  std::string kernel;          // as in the kernel file
  std::vector<ArgValue> args;  // in parameter order once resolved (names mapped to positions)
  std::vector<uint64_t> global_size;  // empty: a single-work-item launch (task)
  std::vector<uint64_t> local_size;   // empty: the runtime's choice (reqd_work_group_size if any)
  int queue = 0;
  bool wait = false;  // host waits for this launch (and all before it) to finish
  YamlPlace place;
  // Where each part was written (the launch's own place when the part is absent), for the
  // errors of check_against_program.
  YamlPlace kernel_place, args_place, global_place, local_place;
};

// A host pipe argument (intel_host_accessible) or an io("name") channel, bound to a buffer: the
// host writes the buffer's elements into it before the kernels run, or reads values from it
// into the buffer (up to its count) after they end.
struct StreamBinding {
  std::string name;  // the kernel argument's name, or the io channel's io("name")
  std::string buffer;
  bool host_writes = true;        // from: buffer -> kernel; into: kernel -> buffer
  std::optional<uint64_t> count;  // values to move; default the buffer's count
  YamlPlace place;
};

struct ExpectedFile {
  std::string buffer;
  std::filesystem::path file;  // raw bytes the buffer must equal
  YamlPlace place;
};

struct DumpSpec {
  std::string buffer;
  std::filesystem::path
      file;  // .bin: raw bytes, .csv: one element per line (lanes comma-separated)
  YamlPlace place;
};

struct Testbench {
  std::filesystem::path path;                       // the testbench file
  std::vector<std::filesystem::path> kernel_files;  // absolute; today exactly one
  std::map<std::string, std::string> defines;
  std::vector<std::filesystem::path> include_dirs;
  std::vector<std::filesystem::path> c_models;  // absolute
  std::vector<BufferSpec> buffers;
  std::vector<StreamBinding> host_pipes;
  std::vector<StreamBinding> io_channels;
  std::vector<LaunchSpec> launches;
  std::vector<std::string>
      compare;  // buffer names compared across builds; default: all written ones
  // False when the file has no `compare:`: then read_testbench sets `compare` to the buffers
  // bound with `into:` and check_against_program adds those passed to non-const pointers.
  bool compare_given = false;
  std::vector<ExpectedFile> expected;
  std::vector<DumpSpec> dumps;
  std::map<std::string, int> depths;  // channel depth overrides for the model: "ch" or "ch[2]" -> N
  std::map<std::string, YamlPlace> depth_places;  // where each of `depths` was written
  const BufferSpec* buffer(const std::string& name) const;
  model::SdkSource source() const;  // the kernel file with its defines, folders and C models
};

// Reads and checks the file's own structure: keys, types, references between sections (a
// launch naming an undefined buffer, a dump of an unknown buffer). Throws TestbenchError.
Testbench read_testbench(const std::filesystem::path& path);

// Checks the launches against the kernels the file declares: the kernel exists, the argument
// count matches its parameters, named arguments exist, a buffer goes to a pointer parameter and
// a number to a scalar one (and fits its type), a buffer holds the element type its pointer
// parameter points to (for a struct, a whole number of the buffer's elements make one), NDRange
// sizes only for NDRange kernels and divisible by the local size, reqd_work_group_size and
// max_work_group_size honoured, host pipes bound to host pipe parameters of the right direction
// and each one used, io channels and depths naming channels of the program; autorun kernels
// are not launched. Resolves named arguments into parameter order (in place) and, without a
// `compare:`, adds the buffers passed to non-const global pointers to `compare`. Throws
// TestbenchError naming the file, line and key.
void check_against_program(Testbench& testbench, const model::SdkProgram& program);

// The bytes of a buffer as its fill says; event fills read the file with the io readers (clear
// errors for a bad file) and set the count when none was given.
std::vector<std::byte> fill_buffer(BufferSpec& buffer);

// Converts a number to `type`'s scalar bytes (lane by lane for vectors), range-checked for
// integer types (TestbenchError naming `place`).
std::vector<std::byte> encode_value(const ElementType& type, const std::vector<double>& lanes,
                                    const YamlPlace& place);

}  // namespace threefold::testbench
