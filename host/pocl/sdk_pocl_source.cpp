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
  std::string text = fmt::format("\n/* threefold: generated for {} */\n",
                                 program.source.filename().string());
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
  text += fmt::format("__kernel void {}(__global uchar* state) {{ __tf_state = state; }}\n",
                      pocl_setup_kernel);
  for (const model::KernelInfo& k : program.kernels)
    if (k.autorun)
      text += fmt::format("__kernel void {}(void) {{\n  while (!__tf_stopped()) {}();\n}}\n",
                          pocl_autorun_wrapper(k.name), k.name);
  return text;
}

}  // namespace

std::string pocl_autorun_wrapper(const std::string& kernel) { return "__tf_autorun_" + kernel; }

PoclProgramSource make_pocl_program_source(const model::SdkSource& source,
                                           const model::SdkProgram& program) {
  const auto prelude = threefold_source_dir() / "host" / "pocl" / "sdk_pocl_prelude.h";
  const auto file = std::filesystem::absolute(source.file);
  PoclProgramSource result;
  result.text = fmt::format("#include \"{}\"\n#include \"{}\"\n",
                            checked(prelude.string(), "the prelude's path"),
                            checked(file.string(), "the kernel file's path"));
  result.text += epilogue(program);
  result.options = "-cl-std=CL2.0";
  for (const auto& [name, value] : source.defines)
    result.options += " -D" + checked(value.empty() ? name : name + "=" + value, "the define");
  result.options += " -I" + checked(file.parent_path().string(), "the kernel's folder");
  for (const auto& dir : source.include_dirs)
    result.options +=
        " -I" + checked(std::filesystem::absolute(dir).string(), "the include folder");
  return result;
}

}  // namespace threefold
