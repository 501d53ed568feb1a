#include "designs/design_kernels.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace threefold {

std::string_view design_name(Design design) {
  switch (design) {
    case Design::simple:
      return "simple";
    case Design::hostpipes:
      return "hostpipes";
    case Design::combined:
      return "combined";
    case Design::channels:
      return "channels";
  }
  return "unknown";
}

std::optional<Design> parse_design(std::string_view name) {
  for (Design d : all_designs)
    if (design_name(d) == name) return d;
  return std::nullopt;
}

std::map<std::string, std::string> KernelConfig::defines() const {
  std::map<std::string, std::string> d{
      {"IMG_W", std::to_string(params.width)},
      {"IMG_H", std::to_string(params.height)},
      {"SCAN_UNROLL", std::to_string(scan_unroll > 0 ? scan_unroll : params.width)},
      {"CA2P_DEPTH", std::to_string(ca2p_depth)},
  };
  for (const auto& [name, value] : extra_defines) d[name] = value;
  return d;
}

namespace {
[[noreturn]] void not_this_design(const char* call) {
  throw std::logic_error(fmt::format("{} called on kernels of another design", call));
}
}  // namespace

void DesignKernels::simple_aggregate(std::span<const int32_t>, int, bool, bool,
                                     std::span<int32_t>) {
  not_this_design("simple_aggregate");
}
void DesignKernels::combined_aggregate(std::span<const int32_t>, bool, bool, std::span<int32_t>) {
  not_this_design("combined_aggregate");
}
void DesignKernels::channels_run(std::span<const int32_t>, bool, bool, std::span<int32_t>) {
  not_this_design("channels_run");
}
void DesignKernels::hostpipes_stream(std::span<const int32_t>, std::span<int32_t>) {
  not_this_design("hostpipes_stream");
}

}  // namespace threefold
