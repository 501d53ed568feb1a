#pragma once
// The seed designs' names (generated from kernels/stereo/DESIGNS), their compile-time
// parameters, and the decoding of their kernels' output buffers (the layouts of
// kernels/stereo/stereo_config.h; every output ends with END_MARK).
#include <cstdint>
#include <initializer_list>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "designs/device_time.hpp"
#include "designs/seed_design_list.hpp"  // generated from kernels/stereo/DESIGNS
#include "stereo/stereo_params.hpp"

namespace threefold {

#define THREEFOLD_DESIGN_ENUMERATOR(name) name,
enum class Design { THREEFOLD_SEED_DESIGNS(THREEFOLD_DESIGN_ENUMERATOR) };
#define THREEFOLD_DESIGN_VALUE(name) Design::name,
inline constexpr Design all_designs[] = {THREEFOLD_SEED_DESIGNS(THREEFOLD_DESIGN_VALUE)};
#undef THREEFOLD_DESIGN_ENUMERATOR
#undef THREEFOLD_DESIGN_VALUE
std::string_view design_name(Design design);
std::optional<Design> parse_design(std::string_view name);
// The seed designs' names in all_designs order, for every list that offers them (CLI choices,
// test parameters); `extra` names go first ("software", "all").
std::vector<std::string> design_names(std::initializer_list<const char*> extra = {});
// The same followed by threefold's own designs beyond the seed's ("streaming").
std::vector<std::string> all_design_names(std::initializer_list<const char*> extra = {});

// Events per packet the host sends per invocation. The paper does not say; 2048 keeps a
// packet's input at 24-32 KiB and its output under W*H*2 + 2048 events.
inline constexpr size_t default_packet_events = 2048;

// The compile-time parameters of a kernel build (the -D NAME=VALUE of aoc, PoCL and g++).
struct KernelConfig {
  StereoParams params;
  int scan_unroll = 0;  // 0: the full width (the paper's choice)
  int ca2p_depth = CA2P_DEPTH;
  size_t packet_events = default_packet_events;      // the host's packet size (sizes some buffers)
  std::map<std::string, std::string> extra_defines;  // -D NAME=VALUE from the command line
  std::map<std::string, std::string> defines() const;
};

// One 4-int record of a device's output, its time made full by `times`; `paper_layout` as below.
PixelEvent decode_device_event(std::span<const int32_t, 4> record, bool paper_layout, Camera camera,
                               DeviceTimeUnwrapper& times);
// Appends the events of an END_MARK-terminated 4-int output buffer; `paper_layout`: (t, x, y, v)
// of `camera` (simple), else (t, xy, v, camera). Throws when the terminator is missing.
void collect_device_events(std::span<const int32_t> out, bool paper_layout, Camera camera,
                           DeviceTimeUnwrapper& times, std::vector<PixelEvent>& into);

}  // namespace threefold
