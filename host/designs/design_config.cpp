#include "designs/design_config.hpp"

#include <stdexcept>

#include "stereo/stereo_config.h"

namespace threefold {

std::vector<std::string> design_names(std::initializer_list<const char*> extra) {
  std::vector<std::string> names(extra.begin(), extra.end());
  for (Design design : all_designs) names.emplace_back(design_name(design));
  return names;
}

std::vector<std::string> all_design_names(std::initializer_list<const char*> extra) {
  std::vector<std::string> names = design_names(extra);
  names.emplace_back("streaming");
  return names;
}

std::string_view design_name(Design design) {
#define THREEFOLD_DESIGN_CASE(name) \
  case Design::name:                \
    return #name;
  switch (design) { THREEFOLD_SEED_DESIGNS(THREEFOLD_DESIGN_CASE) }
#undef THREEFOLD_DESIGN_CASE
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
      // The seed designs' kernels take the deadline as an argument and leave disparity to the
      // host; the streaming design is built for these.
      {"DEADLINE_US", std::to_string(params.deadline_us)},
      {"BLOCK_RADIUS", std::to_string(params.block_radius)},
      {"NUM_DISPARITIES", std::to_string(params.disparities)},
  };
  for (const auto& [name, value] : extra_defines) d[name] = value;
  return d;
}

PixelEvent decode_device_event(std::span<const int32_t, AGG_STRIDE> record, bool paper_layout,
                               Camera camera, DeviceTimeUnwrapper& times) {
  PixelEvent e;
  if (paper_layout) {
    e.x = uint16_t(record[1]);
    e.y = uint16_t(record[2]);
    e.value = record[3];
    e.camera = camera;
  } else {
    e.x = uint16_t(UNPACK_X(record[1]));
    e.y = uint16_t(UNPACK_Y(record[1]));
    e.value = record[2];
    e.camera = record[3] == CAMERA_LEFT ? Camera::left : Camera::right;
  }
  e.t_us = times.full_time(e.camera, record[0]);
  return e;
}

void collect_device_events(std::span<const int32_t> out, bool paper_layout, Camera camera,
                           DeviceTimeUnwrapper& times, std::vector<PixelEvent>& into) {
  for (size_t i = 0; i + AGG_STRIDE <= out.size(); i += AGG_STRIDE) {
    if (out[i] == END_MARK) return;
    into.push_back(
        decode_device_event(out.subspan(i).first<AGG_STRIDE>(), paper_layout, camera, times));
  }
  throw std::runtime_error("kernel output has no END_MARK terminator");
}

}  // namespace threefold
