#pragma once
// What the SDK front end reads from a user's kernel file besides its code (DESIGN 7): the
// kernels with their attributes and parameters, the channels with their payloads and depths, and
// the loop pragmas clang does not know. Every entry carries its source location, so a report can
// point at the line a user wrote.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace threefold::model {

struct SourceLocation {
  std::string file;
  unsigned line = 0, column = 0;
  std::string str() const;  // "file.cl:12" (the file's name, without its folder)
};

struct KernelParam {
  std::string name;
  std::string type;            // as clang spells it, e.g. "__global const int *restrict"
  std::string pointee_type;    // for pointers: the element type ("int", "float4")
  uint64_t pointee_bytes = 0;  // for pointers: the element size
  uint64_t value_bytes = 0;    // for scalars and vectors: the size passed by value
  enum class Kind { global_pointer, constant_pointer, local_pointer, scalar, pipe } kind{};
  bool host_pipe = false;             // intel_host_accessible
  bool read_only_pipe = false;        // __read_only pipe (the host writes it)
  uint64_t local_mem_size_bytes = 0;  // local_mem_size(N) on a __local pointer; 0: none given
};

struct KernelInfo {
  std::string name;
  SourceLocation location;
  bool task = false;  // `task` or max_global_work_dim(0): a single-work-item kernel
  bool autorun = false;
  std::optional<int> max_global_work_dim;
  int compute_units[3] = {1, 1, 1};  // num_compute_units(X[, Y[, Z]])
  std::optional<std::vector<uint64_t>> reqd_work_group_size;
  std::optional<uint64_t> max_work_group_size;
  int simd_work_items = 1;                       // num_simd_work_items
  std::optional<int> scheduler_target_fmax_mhz;  // the clock aoc pipelines this kernel for
  std::vector<KernelParam> params;
  // Calls get_global_id() or another work-item function, or barrier() (from the IR).
  bool uses_work_item_functions = true;
  int total_compute_units() const { return compute_units[0] * compute_units[1] * compute_units[2]; }
  // Single-work-item: `task`, max_global_work_dim(0), autorun (which implies it), or no
  // work-item function called (aoc's inference, frontend/single_work_item.hpp).
  bool single_work_item() const {
    return task || autorun || max_global_work_dim == 0 || !uses_work_item_functions;
  }
};

struct ChannelInfo {
  std::string name;
  SourceLocation location;
  std::string payload_type;  // as clang spells it
  uint64_t payload_bytes = 0;
  std::vector<uint64_t> extents;  // array dimensions, empty for a single channel
  int depth = 0;                  // declared depth; 0: none given
  std::optional<std::string> io;  // io("name"): an external I/O channel
  uint64_t elements() const;
  std::string element_name(uint64_t flat_index) const;  // "ch", "ch[2]", "ch[1][3]"
};

struct LoopPragma {
  SourceLocation location;
  std::string name;  // "ii", "ivdep", "loop_coalesce", "max_concurrency", ...
  std::optional<int64_t> value;
};

struct MemoryAttributes {
  std::string variable;
  std::string function;  // the function it is declared in; empty at program scope
  SourceLocation location;
  std::map<std::string, std::vector<int64_t>> attributes;  // "numbanks" -> {4}, "register" -> {}
};

// A function declared in the kernel file and called, but defined nowhere: on the board an HDL
// library function (an RTL block with an OpenCL declaration).
struct ExternalFunction {
  std::string name;
  SourceLocation location;
};

struct SdkProgram {
  std::filesystem::path source;
  std::vector<KernelInfo> kernels;
  std::vector<ChannelInfo> channels;
  std::vector<LoopPragma> loop_pragmas;
  std::vector<MemoryAttributes> memories;
  std::vector<ExternalFunction> external_functions;  // declared, used, defined nowhere
  std::vector<std::string> c_models;                 // the C model files, absolute
  std::vector<ExternalFunction> modelled_functions;  // the functions the C models define
  const KernelInfo* kernel(const std::string& name) const;
  const ChannelInfo* channel(const std::string& name) const;
};

}  // namespace threefold::model
