#include "pocl/sdk_pocl_source.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "support/source_paths.hpp"

namespace threefold {
namespace {

// An OpenCL build option is split at white space; #include takes no escapes.
std::string checked(const std::string& text, const std::string& what) {
  for (char c : text)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '"' || c == '\\')
      throw std::invalid_argument(fmt::format(
          "pocl: {} '{}' has white space, a quote or a backslash, which OpenCL build options "
          "and #include cannot carry",
          what, text));
  return text;
}

std::string epilogue(const model::SdkProgram& program) {
  std::string text =
      fmt::format("\n/* threefold: generated for {} */\n", program.source.filename().string());
  text += "int __tf_channel_index(const __global void* __tf_address) {\n";
  text += "  const __global uchar* __tf_at = (const __global uchar*)__tf_address;\n";
  uint64_t ring = 0;
  for (const model::ChannelInfo& c : program.channels) {
    const uint64_t elements = c.elements();
    text += fmt::format(
        "  if (__tf_at >= (const __global uchar*)&{0} && __tf_at < (const __global uchar*)(&{0} "
        "+ 1))\n"
        "    return {1} + (int)((__tf_at - (const __global uchar*)&{0}) / (sizeof({0}) / {2}));\n",
        c.name, ring, elements);
    ring += elements;
  }
  text += "  return -1;\n}\n\n";
  // PoCL builds each kernel into a shared object of its own, each with its own copy of the
  // program-scope variables: every kernel the host enqueues is a wrapper that hands the rings
  // to its copy first.
  for (const model::KernelInfo& k : program.kernels) {
    if (k.autorun) {
      text += fmt::format(
          "__kernel void {}(__global uchar* __tf_rings) {{\n"
          "  __tf_state = __tf_rings;\n"
          "  while (!__tf_stopped()) {}();\n"
          "}}\n",
          pocl_autorun_wrapper(k.name), k.name);
      continue;
    }
    std::string params, args;
    for (const model::KernelParam& p : k.params) {
      // A pipe is what the prelude's `pipe` makes of it: a value of the element type.
      const std::string type =
          p.kind == model::KernelParam::Kind::pipe ? "const " + p.pointee_type : p.type;
      params += fmt::format(", {} {}", type, p.name);
      args += fmt::format("{}{}", args.empty() ? "" : ", ", p.name);
    }
    text += fmt::format(
        "__kernel void {}(__global uchar* __tf_rings{}) {{\n"
        "  __tf_state = __tf_rings;\n"
        "  {}({});\n"
        "}}\n",
        pocl_launch_wrapper(k.name), params, k.name, args);
  }
  return text;
}

}  // namespace

std::string pocl_autorun_wrapper(const std::string& kernel) { return "__tf_autorun_" + kernel; }
std::string pocl_launch_wrapper(const std::string& kernel) { return "__tf_launch_" + kernel; }

PoclProgramSource make_pocl_program_source(const model::SdkSource& source,
                                           const model::SdkModule& module) {
  const auto prelude = threefold_source_dir() / "host" / "pocl" / "sdk_pocl_prelude.h";
  const auto file = std::filesystem::absolute(source.file);
  const std::string* rewritten = nullptr;
  for (const auto& [path, text] : module.rewritten_files) {
    if (std::filesystem::weakly_canonical(path) == std::filesystem::weakly_canonical(file)) {
      rewritten = &text;
      continue;
    }
    throw std::invalid_argument(fmt::format(
        "pocl: {}: a __local array declared in a helper function of an included file, not "
        "supported on the pocl target (only the kernel file's own helpers are)",
        std::filesystem::path(path).filename().string()));
  }
  PoclProgramSource result;
  result.text = fmt::format("#include \"{}\"\n", checked(prelude.string(), "the prelude's path"));
  for (const std::string& model : module.program.c_models)
    result.text += fmt::format("#include \"{}\"\n", checked(model, "the C model's path"));
  if (rewritten)
    result.text += fmt::format("#line 1 \"{}\"\n{}\n",
                               checked(file.string(), "the kernel file's path"), *rewritten);
  else
    result.text +=
        fmt::format("#include \"{}\"\n", checked(file.string(), "the kernel file's path"));
  result.text += epilogue(module.program);
  // -w: PoCL's clang would print "N warnings generated." on stderr (the SDK's attributes and
  // pragmas it does not know), and only when the program is not in PoCL's cache.
  result.options = "-cl-std=CL2.0 -w";
  for (const auto& [name, value] : source.defines)
    result.options += " -D" + checked(value.empty() ? name : name + "=" + value, "the define");
  result.options += " -I" + checked(file.parent_path().string(), "the kernel's folder");
  for (const auto& dir : source.include_dirs)
    result.options +=
        " -I" + checked(std::filesystem::absolute(dir).string(), "the include folder");
  return result;
}

}  // namespace threefold
