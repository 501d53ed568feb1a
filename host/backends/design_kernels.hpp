#pragma once
// What the host of each seed design needs from its kernels, independent of the build that runs
// them (golden C++, PoCL, later the cycle model). Buffers use the layouts of
// kernels/stereo/stereo_config.h; every output ends with END_MARK.
#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "stereo/stereo_params.hpp"

namespace threefold {

enum class Design { simple, hostpipes, combined, channels };
std::string_view design_name(Design design);
std::optional<Design> parse_design(std::string_view name);
inline constexpr Design all_designs[] = {Design::simple, Design::hostpipes, Design::combined,
                                         Design::channels};
// The seed designs' names in all_designs order, for every list that offers them (CLI choices,
// test parameters); `extra` names go first ("software", "all").
std::vector<std::string> design_names(std::initializer_list<const char*> extra = {});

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

// One backend's kernels of one design. Each call is one kernel invocation (or, for channels,
// the two kernels' invocations for one packet).
class DesignKernels {
 public:
  virtual ~DesignKernels() = default;
  // simple: 4-int events of camera `scr`; out: 4-int aggregated events (t, x, y, acc).
  virtual void simple_aggregate(std::span<const int32_t> events, int scr, bool initialize,
                                bool flush, std::span<int32_t> out);
  // combined: 3-int packed events; out: 4-int aggregated events (t, xy, acc, camera).
  virtual void combined_aggregate(std::span<const int32_t> events, bool initialize, bool flush,
                                  std::span<int32_t> out);
  // channels: 3-int packed events; out: 4-int level events (t, xy, level, camera).
  virtual void channels_run(std::span<const int32_t> events, bool initialize, bool flush,
                            std::span<int32_t> out);
  // hostpipes: the whole stream of 4-int events (t, x, y, p | camera << 8); out: int4 aggregated
  // events (t, xy, acc, camera) ended by the end packet.
  virtual void hostpipes_stream(std::span<const int32_t> events, std::span<int32_t> out);

  // How this backend ran (e.g. "concurrent kernels on 2 queues"), for reports.
  virtual std::string execution_mode() const = 0;
  // The largest channel fill seen, by channel name (where the backend can tell).
  virtual std::map<std::string, int> channel_max_fill() const { return {}; }
};

// Appends the events of an END_MARK-terminated 4-int output buffer; `paper_layout`: (t, x, y, v)
// of `camera` (simple), else (t, xy, v, camera). Throws when the terminator is missing.
void collect_device_events(std::span<const int32_t> out, bool paper_layout, Camera camera,
                           std::vector<PixelEvent>& into);

}  // namespace threefold
