#include "cli/kernel_file_options.hpp"

#include <fmt/format.h>

#include "cli/commands.hpp"
#include "frontend/sdk_hls.hpp"

namespace threefold::cli {

void add_kernel_file_options(CLI::App& command, model::SdkSource& source) {
  command
      .add_option("kernel", source.file, "The kernel file (.cl), in the Intel FPGA SDK's syntax")
      ->required();
  command
      .add_option_function<std::vector<std::string>>(
          "-D,--define",
          [&source](const std::vector<std::string>& items) {
            for (const std::string& item : items) {
              if (item.empty() || item[0] == '=')
                throw CLI::ValidationError("-D", "expected NAME or NAME=VALUE, got '" + item + "'");
              const auto eq = item.find('=');
              source.defines[item.substr(0, eq)] =
                  eq == std::string::npos ? "1" : item.substr(eq + 1);
            }
          },
          "A macro for the kernel, NAME or NAME=VALUE, as aoc takes it (repeatable)")
      ->allow_extra_args(false)
      ->type_name("NAME[=VALUE]");
  command
      .add_option_function<std::vector<std::string>>(
          "-I,--include",
          [&source](const std::vector<std::string>& items) {
            for (const std::string& item : items) source.include_dirs.emplace_back(item);
          },
          "A folder to search for #include files (repeatable; the kernel's folder comes first)")
      ->allow_extra_args(false)
      ->type_name("DIR");
  command
      .add_option_function<std::vector<std::string>>(
          "--c-model",
          [&source](const std::vector<std::string>& items) {
            for (const std::string& item : items) source.c_models.emplace_back(item);
          },
          "An OpenCL C file defining an HDL library function the kernel only declares (the C "
          "model an SDK library ships for emulation; repeatable)")
      ->allow_extra_args(false)
      ->type_name("FILE");
}

model::SdkModule compile_kernel_file(const model::SdkSource& source) {
  try {
    model::SdkModule module = model::compile_sdk_source(source);
    if (!module.warnings.empty()) fmt::print(stderr, "{}", module.warnings);
    model::prepare_for_hls(module);
    return module;
  } catch (const model::FrontendError& e) {
    fmt::print(stderr, "{}\n", e.what());
    throw ExitStatus{1};
  }
}

std::vector<model::CheckFinding> kernel_file_findings(const model::SdkModule& module,
                                                      model::ChannelGraph* graph) {
  model::ChannelGraph checked = model::check_channels(*module.module, module.program);
  std::vector<model::CheckFinding> findings = checked.findings;
  for (const std::string& message : model::missing_c_models(module.program))
    findings.push_back({model::CheckFinding::Severity::error, message});
  if (graph) *graph = std::move(checked);
  return findings;
}

FindingCounts print_findings(const std::vector<model::CheckFinding>& findings) {
  FindingCounts counts;
  for (const model::CheckFinding& f : findings) {
    const bool is_error = f.severity == model::CheckFinding::Severity::error;
    (is_error ? counts.errors : counts.warnings)++;
    fmt::print(stderr, "{}: {}\n", is_error ? "error" : "warning", f.message);
  }
  return counts;
}

}  // namespace threefold::cli
