// A testbench's launches, host pipes, io channels and depths against the kernels its file
// declares (check_against_program): every argument has the kind and the type its parameter
// takes, NDRange sizes suit the kernel, and every binding names something the program has.
#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <sstream>

#include "file/testbench_detail.hpp"
#include "frontend/sdk_program.hpp"

namespace threefold::testbench {
namespace {

using detail::fail;
using detail::join;
using detail::number_str;
using model::KernelInfo;
using model::KernelParam;

// A parameter's type as clang spells it, without the qualifiers that do not change its bytes.
std::string unqualified(const std::string& spelling) {
  static const std::set<std::string> qualifiers{"const",      "volatile",  "restrict",
                                                "__restrict", "__private", "private"};
  std::istringstream words(spelling);
  std::vector<std::string> kept;
  for (std::string w; words >> w;)
    if (!qualifiers.contains(w)) kept.push_back(w);
  return join(kept, " ");
}

// The element type of a scalar, vector or pointee spelling, if it is an OpenCL C one.
std::optional<ElementType> opencl_type(const std::string& spelling) {
  const std::string s = unqualified(spelling);
  if (s == "size_t" || s == "uintptr_t") return ElementType{"ulong", 1};
  if (s == "ptrdiff_t" || s == "intptr_t") return ElementType{"long", 1};
  return ElementType::parse(s);
}

// `__global const int *restrict`: the pointee is const (what precedes the last '*').
bool points_to_const(const KernelParam& p) {
  const std::string before = p.type.substr(0, p.type.rfind('*'));
  std::istringstream words(before);
  for (std::string w; words >> w;)
    if (w == "const") return true;
  return false;
}

std::string sizes_str(const std::vector<uint64_t>& sizes) {
  std::vector<std::string> items;
  for (const uint64_t s : sizes) items.push_back(std::to_string(s));
  return fmt::format("[{}]", join(items));
}

std::string value_str(const ArgValue& arg) {
  std::vector<std::string> items;
  for (const double v : arg.values) items.push_back(number_str(v));
  return arg.kind == ArgValue::Kind::vector ? fmt::format("[{}]", join(items)) : join(items);
}

std::string param_names(const KernelInfo& k) {
  std::vector<std::string> names;
  for (const KernelParam& p : k.params) names.push_back(p.name);
  return join(names);
}

std::string arity(const KernelInfo& k, size_t given) {
  const size_t n = k.params.size();
  if (n == 0) return fmt::format("kernel {} takes no arguments, {} given", k.name, given);
  return fmt::format("kernel {} takes {} argument{} ({}), {} given", k.name, n, n == 1 ? "" : "s",
                     param_names(k), given);
}

// The arguments in parameter order; those given by name are placed by their names.
void resolve_names(LaunchSpec& launch, const KernelInfo& k) {
  const bool by_name = !launch.args.empty() && !launch.args.front().param.empty();
  if (!by_name) {
    if (launch.args.size() != k.params.size())
      fail(launch.args_place, arity(k, launch.args.size()));
    for (size_t i = 0; i < k.params.size(); ++i) launch.args[i].param = k.params[i].name;
    return;
  }
  std::vector<std::optional<ArgValue>> ordered(k.params.size());
  for (ArgValue& arg : launch.args) {
    size_t i = 0;
    while (i < k.params.size() && k.params[i].name != arg.param) ++i;
    if (i == k.params.size()) {
      fail(arg.place, k.params.empty()
                          ? fmt::format("kernel {} takes no arguments", k.name)
                          : fmt::format("kernel {} has no parameter '{}' (parameters: {})", k.name,
                                        arg.param, param_names(k)));
    }
    ordered[i] = std::move(arg);
  }
  std::vector<std::string> missing;
  for (size_t i = 0; i < ordered.size(); ++i)
    if (!ordered[i]) missing.push_back(k.params[i].name);
  if (!missing.empty())
    fail(launch.args_place,
         fmt::format("{} (missing: {})", arity(k, launch.args.size()), join(missing)));
  launch.args.clear();
  for (auto& arg : ordered) launch.args.push_back(std::move(*arg));
}

std::string kind_str(const KernelParam& p) {
  switch (p.kind) {
    case KernelParam::Kind::global_pointer:
    case KernelParam::Kind::constant_pointer:
      return fmt::format("a pointer ({})", p.type);
    case KernelParam::Kind::local_pointer:
      return fmt::format("a __local pointer ({})", p.type);
    case KernelParam::Kind::scalar:
      return fmt::format("a scalar ({})", p.type);
    case KernelParam::Kind::pipe:
      return fmt::format("a pipe ({})", p.type);
  }
  return p.type;
}

// What the parameter takes, after "parameter 'x' is ...; ".
std::string wants(const KernelParam& p) {
  switch (p.kind) {
    case KernelParam::Kind::global_pointer:
    case KernelParam::Kind::constant_pointer:
      return "give it a buffer";
    case KernelParam::Kind::local_pointer:
      return "give it {local: BYTES}";
    case KernelParam::Kind::scalar:
      return "give it a number";
    case KernelParam::Kind::pipe:
      return "give it the name of a host_pipes entry";
  }
  return "";
}

std::string given_str(const ArgValue& arg) {
  switch (arg.kind) {
    case ArgValue::Kind::buffer:
      return fmt::format("buffer '{}'", arg.buffer);
    case ArgValue::Kind::host_pipe:
      return fmt::format("host pipe '{}'", arg.buffer);
    case ArgValue::Kind::local_bytes:
      return fmt::format("{{local: {}}}", arg.local_bytes);
    case ArgValue::Kind::scalar:
    case ArgValue::Kind::vector:
      return value_str(arg);
  }
  return "";
}

[[noreturn]] void wrong_kind(const ArgValue& arg, const KernelParam& p) {
  fail(arg.place, fmt::format("parameter '{}' is {}; {}, not {}", p.name, kind_str(p), wants(p),
                              given_str(arg)));
}

void check_buffer_type(const ArgValue& arg, const KernelParam& p, const BufferSpec& b) {
  if (const auto pointee = opencl_type(p.pointee_type)) {
    if (!(*pointee == b.type))
      fail(arg.place, fmt::format("buffer '{}' holds {}, parameter '{}' points to {}", b.name,
                                  b.type.str(), p.name, pointee->str()));
    return;
  }
  // A struct or other type the file cannot name: a whole number of elements must make one.
  if (unqualified(p.pointee_type) == "void" || p.pointee_bytes == 0) return;
  if (p.pointee_bytes % static_cast<uint64_t>(b.type.bytes()) != 0)
    fail(arg.place, fmt::format("buffer '{}' holds {} ({} bytes), parameter '{}' points to {} ({} "
                                "bytes)",
                                b.name, b.type.str(), b.type.bytes(), p.name, p.pointee_type,
                                p.pointee_bytes));
}

struct PipeUse {
  const KernelInfo* kernel;
  const KernelParam* param;
};

void check_arg(const Testbench& tb, const KernelInfo& k, const KernelParam& p, const ArgValue& arg,
               std::set<std::string>& written, std::map<std::string, PipeUse>& pipes) {
  switch (p.kind) {
    case KernelParam::Kind::global_pointer:
    case KernelParam::Kind::constant_pointer: {
      if (arg.kind != ArgValue::Kind::buffer) wrong_kind(arg, p);
      const BufferSpec* b = tb.buffer(arg.buffer);
      if (!b) fail(arg.place, fmt::format("no buffer '{}'", arg.buffer));
      check_buffer_type(arg, p, *b);
      if (p.kind == KernelParam::Kind::global_pointer && !points_to_const(p))
        written.insert(b->name);
      return;
    }
    case KernelParam::Kind::local_pointer:
      if (arg.kind != ArgValue::Kind::local_bytes) wrong_kind(arg, p);
      if (p.pointee_bytes > 1 && arg.local_bytes % p.pointee_bytes != 0)
        fail(arg.place, fmt::format("{} bytes is not a whole number of {} ({} bytes)",
                                    arg.local_bytes, p.pointee_type, p.pointee_bytes));
      return;
    case KernelParam::Kind::scalar: {
      if (arg.kind != ArgValue::Kind::scalar && arg.kind != ArgValue::Kind::vector)
        wrong_kind(arg, p);
      const auto type = opencl_type(p.type);
      if (!type)
        fail(arg.place, fmt::format("parameter '{}' has type {}, which a testbench file cannot "
                                    "pass (numbers go to scalar and vector parameters)",
                                    p.name, p.type));
      encode_value(*type, arg.values, arg.place);
      return;
    }
    case KernelParam::Kind::pipe:
      if (arg.kind != ArgValue::Kind::host_pipe) wrong_kind(arg, p);
      if (!p.host_pipe)
        fail(arg.place, fmt::format("parameter '{}' is a pipe without intel_host_accessible; a "
                                    "testbench file drives only host pipes",
                                    p.name));
      pipes.try_emplace(arg.buffer, PipeUse{&k, &p});
      return;
  }
}

void check_sizes(const LaunchSpec& launch, const KernelInfo& k) {
  if (k.single_work_item()) {
    // An NDRange of one work-item is how clEnqueueNDRangeKernel launches one.
    const auto one = [](const std::vector<uint64_t>& sizes) {
      return std::all_of(sizes.begin(), sizes.end(), [](uint64_t s) { return s == 1; });
    };
    if (!one(launch.global_size) || !one(launch.local_size))
      fail(launch.global_place,
           fmt::format("kernel {} is a single-work-item kernel{}; omit global and local (or give "
                       "an NDRange of one work-item)",
                       k.name,
                       k.uses_work_item_functions ? "" : " (it calls no work-item function)"));
    return;
  }
  if (launch.global_size.empty())
    fail(launch.place,
         fmt::format("kernel {} is an NDRange kernel; give its global size (global: [N])", k.name));
  const size_t dims = launch.global_size.size();
  for (size_t d = 0; d < launch.local_size.size(); ++d) {
    if (launch.global_size[d] % launch.local_size[d] != 0)
      fail(launch.global_place,
           fmt::format("global size {} is not a multiple of the local size {}{}",
                       launch.global_size[d], launch.local_size[d],
                       dims > 1 ? fmt::format(" in dimension {}", d) : ""));
  }
  if (k.reqd_work_group_size) {
    const std::vector<uint64_t>& reqd = *k.reqd_work_group_size;
    const std::string attribute = fmt::format("reqd_work_group_size({})", join([&] {
                                                std::vector<std::string> items;
                                                for (const uint64_t r : reqd)
                                                  items.push_back(std::to_string(r));
                                                return items;
                                              }()));
    std::vector<uint64_t> global = launch.global_size, local = launch.local_size;
    global.resize(reqd.size(), 1);
    if (!local.empty()) {
      local.resize(reqd.size(), 1);
      if (local != reqd)
        fail(launch.local_place, fmt::format("local {} differs from kernel {}'s {}",
                                             sizes_str(launch.local_size), k.name, attribute));
    }
    for (size_t d = 0; d < reqd.size(); ++d) {
      if (reqd[d] != 0 && global[d] % reqd[d] != 0)
        fail(launch.global_place, fmt::format("global {} is not a multiple of kernel {}'s {}",
                                              sizes_str(launch.global_size), k.name, attribute));
    }
  }
  if (k.max_work_group_size && !launch.local_size.empty()) {
    uint64_t items = 1;
    for (const uint64_t l : launch.local_size) items *= l;
    if (items > *k.max_work_group_size)
      fail(launch.local_place,
           fmt::format("local {} has {} work-items, more than kernel {}'s "
                       "max_work_group_size({})",
                       sizes_str(launch.local_size), items, k.name, *k.max_work_group_size));
  }
}

void check_host_pipes(const Testbench& tb, const std::map<std::string, PipeUse>& pipes) {
  for (const StreamBinding& binding : tb.host_pipes) {
    const auto use = pipes.find(binding.name);
    if (use == pipes.end())
      fail(binding.place, "no launch passes this host pipe to a pipe parameter");
    const KernelParam& p = *use->second.param;
    const std::string& kernel = use->second.kernel->name;
    if (binding.host_writes && !p.read_only_pipe)
      fail(binding.place, fmt::format("pipe parameter '{}' of kernel {} is __write_only: the "
                                      "kernel writes it, so bind it with into:",
                                      p.name, kernel));
    if (!binding.host_writes && p.read_only_pipe)
      fail(binding.place, fmt::format("pipe parameter '{}' of kernel {} is __read_only: the kernel "
                                      "reads it, so bind it with from:",
                                      p.name, kernel));
    const BufferSpec* b = tb.buffer(binding.buffer);
    const auto element = opencl_type(p.pointee_type);
    if (b && element && !(*element == b->type))
      fail(binding.place, fmt::format("buffer '{}' holds {}, pipe '{}' carries {}", b->name,
                                      b->type.str(), p.name, element->str()));
    if (b && !element && p.pointee_bytes != static_cast<uint64_t>(b->type.bytes()))
      fail(binding.place, fmt::format("buffer '{}' holds {} ({} bytes), pipe '{}' carries {} ({} "
                                      "bytes)",
                                      b->name, b->type.str(), b->type.bytes(), p.name,
                                      p.pointee_type, p.pointee_bytes));
  }
}

void check_io_channels(const Testbench& tb, const model::SdkProgram& program,
                       const std::string& source) {
  std::vector<std::string> io_names;
  for (const model::ChannelInfo& c : program.channels)
    if (c.io) io_names.push_back(*c.io);
  for (const StreamBinding& binding : tb.io_channels) {
    const model::ChannelInfo* channel = nullptr;
    for (const model::ChannelInfo& c : program.channels)
      if (c.io == binding.name) channel = &c;
    if (!channel)
      fail(binding.place,
           fmt::format(
               "no channel in {} is declared io(\"{}\") ({})", source, binding.name,
               io_names.empty() ? "it declares no io channels" : "io channels: " + join(io_names)));
    const BufferSpec* b = tb.buffer(binding.buffer);
    const auto payload = opencl_type(channel->payload_type);
    if (b && payload && !(*payload == b->type))
      fail(binding.place, fmt::format("buffer '{}' holds {}, channel {} carries {}", b->name,
                                      b->type.str(), channel->name, payload->str()));
    if (b && !payload && channel->payload_bytes != static_cast<uint64_t>(b->type.bytes()))
      fail(binding.place, fmt::format("buffer '{}' holds {} ({} bytes), channel {} carries {} ({} "
                                      "bytes)",
                                      b->name, b->type.str(), b->type.bytes(), channel->name,
                                      channel->payload_type, channel->payload_bytes));
  }
}

void check_depths(const Testbench& tb, const model::SdkProgram& program,
                  const std::string& source) {
  std::vector<std::string> names;
  for (const model::ChannelInfo& c : program.channels) names.push_back(c.name);
  for (const auto& [name, depth] : tb.depths) {
    const std::string base = name.substr(0, name.find('['));
    const model::ChannelInfo* channel = nullptr;
    for (const model::ChannelInfo& c : program.channels)
      if (c.name == base) channel = &c;
    const auto written = tb.depth_places.find(name);
    const YamlPlace where = written != tb.depth_places.end()
                                ? written->second
                                : YamlPlace{tb.path, 0, "depths." + name};
    if (!channel)
      fail(where,
           fmt::format("no channel '{}' in {} ({})", base, source,
                       names.empty() ? "it declares no channels" : "channels: " + join(names)));
    if (base == name) continue;
    bool found = false;
    for (uint64_t i = 0; i < channel->elements() && !found; ++i)
      found = channel->element_name(i) == name;
    if (!found)
      fail(where,
           fmt::format("'{}' is not an element of channel {} ({} to {})", name, base,
                       channel->element_name(0), channel->element_name(channel->elements() - 1)));
  }
}

}  // namespace

void check_against_program(Testbench& tb, const model::SdkProgram& program) {
  const std::string source = program.source.filename().string();
  std::vector<std::string> kernels;
  for (const KernelInfo& k : program.kernels) kernels.push_back(k.name);
  std::set<std::string> written;
  std::map<std::string, PipeUse> pipes;
  for (LaunchSpec& launch : tb.launches) {
    const KernelInfo* kernel = nullptr;
    for (const KernelInfo& k : program.kernels)
      if (k.name == launch.kernel) kernel = &k;
    if (!kernel)
      fail(launch.kernel_place,
           fmt::format("no kernel '{}' in {} ({})", launch.kernel, source,
                       kernels.empty() ? "it declares no kernels" : "kernels: " + join(kernels)));
    if (kernel->autorun)
      fail(launch.kernel_place, fmt::format("kernel {} is autorun: it starts by itself when the "
                                            "program is loaded and cannot be launched",
                                            kernel->name));
    resolve_names(launch, *kernel);
    for (size_t i = 0; i < kernel->params.size(); ++i)
      check_arg(tb, *kernel, kernel->params[i], launch.args[i], written, pipes);
    check_sizes(launch, *kernel);
  }
  check_host_pipes(tb, pipes);
  check_io_channels(tb, program, source);
  check_depths(tb, program, source);
  if (!tb.compare_given) {
    std::vector<std::string> compare;
    for (const BufferSpec& b : tb.buffers) {
      bool bound = written.contains(b.name);
      for (const auto* bindings : {&tb.host_pipes, &tb.io_channels})
        for (const StreamBinding& s : *bindings) bound |= !s.host_writes && s.buffer == b.name;
      if (bound) compare.push_back(b.name);
    }
    tb.compare = compare;
  }
}

}  // namespace threefold::testbench
