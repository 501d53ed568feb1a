#include "designs/seed_designs.hpp"

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>

namespace threefold {
namespace {

void check_times_fit(std::span<const Event> events) {
  for (size_t i = 0; i < events.size(); ++i) {
    if (events[i].t_us < 0 || events[i].t_us >= EMPTY_TIME)
      throw std::runtime_error(
          fmt::format("event {}: timestamp {} us does not fit the kernels' 32-bit times (0 .. {})",
                      i, events[i].t_us, EMPTY_TIME - 1));
  }
}

// An output buffer large enough for one invocation: each input event adds at most one occupied
// pixel, and every pixel of both cameras may leave at once.
size_t output_ints(size_t input_events, const StereoParams& p) {
  return (input_events + size_t(NUM_SCR) * p.width * p.height + 1) * AGG_STRIDE;
}

void pack3(const Event& e, std::vector<int32_t>& into) {
  into.push_back(int32_t(e.t_us));
  into.push_back(PACK_XY(int32_t(e.x), int32_t(e.y)));
  into.push_back(PACK_PC(int32_t(e.polarity), int32_t(e.camera)));
}

}  // namespace

// Appends the events of an END_MARK-terminated 4-int buffer; `paper_layout`: (t, x, y, v) with
// the camera given, else (t, xy, v, camera).

DesignRun run_seed_design(Design design, DesignKernels& kernels, std::span<const Event> events,
                          const StereoParams& params, size_t packet_events) {
  check_times_fit(events);
  DesignRun run;
  run.design = design;
  run.device_stage = design == Design::channels ? "levels" : "aggregated";
  run.canonical_order = design != Design::simple;
  const auto start = std::chrono::steady_clock::now();

  std::vector<int32_t> input, output;
  const size_t packets = std::max<size_t>(1, (events.size() + packet_events - 1) / packet_events);
  auto packet_of = [&](size_t k) {
    const size_t begin = k * packet_events;
    return events.subspan(begin, std::min(packet_events, events.size() - begin));
  };
  switch (design) {
    case Design::simple:
      // Per packet, the left camera's events, then the right camera's: one invocation each.
      for (size_t k = 0; k < packets; ++k) {
        const auto packet = packet_of(k);
        const bool last = k + 1 == packets;
        for (Camera camera : {Camera::left, Camera::right}) {
          input.clear();
          for (const Event& e : packet) {
            if (e.camera != camera) continue;
            input.insert(input.end(),
                         {int32_t(e.t_us), int32_t(e.x), int32_t(e.y), int32_t(e.polarity)});
          }
          output.assign(output_ints(input.size() / EVENT_STRIDE, params), 0);
          // Only the very first invocation initialises: it resets both cameras' memories.
          const bool first = k == 0 && camera == Camera::left;
          kernels.simple_aggregate(input, int(camera), first, last, output);
          ++run.kernel_invocations;
          collect_device_events(output, true, camera, run.device_events);
        }
      }
      break;
    case Design::combined:
    case Design::channels:
      for (size_t k = 0; k < packets; ++k) {
        const auto packet = packet_of(k);
        input.clear();
        for (const Event& e : packet) pack3(e, input);
        output.assign(output_ints(packet.size(), params), 0);
        if (design == Design::combined) {
          kernels.combined_aggregate(input, k == 0, k + 1 == packets, output);
          ++run.kernel_invocations;
        } else {
          kernels.channels_run(input, k == 0, k + 1 == packets, output);
          run.kernel_invocations += 2;
        }
        collect_device_events(output, false, Camera::left, run.device_events);
      }
      break;
    case Design::hostpipes:
      input.clear();
      for (const Event& e : events)
        input.insert(input.end(), {int32_t(e.t_us), int32_t(e.x), int32_t(e.y),
                                   PACK_PC(int32_t(e.polarity), int32_t(e.camera))});
      output.assign(output_ints(events.size(), params), 0);
      kernels.hostpipes_stream(input, output);
      run.kernel_invocations = 1;
      collect_device_events(output, false, Camera::left, run.device_events);
      break;
  }

  // The host's stages: level production (unless the device did it) and disparity.
  HostStages host(params);
  for (const PixelEvent& e : run.device_events) {
    if (design == Design::channels) {
      host.push_level(e, run.disparities);
    } else {
      host.push(e, run.disparities);
    }
  }
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.counts.input_events = events.size();
  for (const Event& e : events) ++run.counts.input_per_camera[size_t(e.camera)];
  run.counts.aggregated_events = run.device_events.size();
  run.counts.disparity_events = run.disparities.size();
  return run;
}

}  // namespace threefold
