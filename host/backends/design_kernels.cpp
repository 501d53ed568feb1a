#include "backends/design_kernels.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "stereo/stereo_config.h"

namespace threefold {

std::vector<std::string> design_names(std::initializer_list<const char*> extra) {
  std::vector<std::string> names(extra.begin(), extra.end());
  for (Design design : all_designs) names.emplace_back(design_name(design));
  return names;
}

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

void collect_device_events(std::span<const int32_t> out, bool paper_layout, Camera camera,
                           std::vector<PixelEvent>& into) {
  for (size_t i = 0; i + AGG_STRIDE <= out.size(); i += AGG_STRIDE) {
    if (out[i] == END_MARK) return;
    PixelEvent e;
    e.t_us = out[i];
    if (paper_layout) {
      e.x = uint16_t(out[i + 1]);
      e.y = uint16_t(out[i + 2]);
      e.value = out[i + 3];
      e.camera = camera;
    } else {
      e.x = uint16_t(UNPACK_X(out[i + 1]));
      e.y = uint16_t(UNPACK_Y(out[i + 1]));
      e.value = out[i + 2];
      e.camera = out[i + 3] == CAMERA_LEFT ? Camera::left : Camera::right;
    }
    into.push_back(e);
  }
  throw std::runtime_error("kernel output has no END_MARK terminator");
}

}  // namespace threefold
