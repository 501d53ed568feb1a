#include "designs/seed_designs.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "designs/host_launches.hpp"

namespace threefold {
namespace {

// An output buffer large enough for one invocation: each input event adds at most one occupied
// pixel, and every pixel of both cameras may leave at once.
size_t output_ints(size_t input_events, const StereoParams& p) {
  return (input_events + size_t(NUM_SCR) * p.width * p.height + 1) * AGG_STRIDE;
}

}  // namespace

// What one host program shares across its steps: the build, the host's own stages (level
// production unless the device did it, then disparity), and the host's time where it is modelled.
class SeedHost {
 public:
  SeedHost(const SeedDesign& design, KernelBackend& backend, const StereoParams& params,
           DesignRun& run, const DesignOutputs& outputs)
      : design_(design), backend_(backend), run_(run), outputs_(outputs), stages_(params) {}

  KernelBackend& backend() { return backend_; }
  void launch(KernelLaunch launch) {
    backend_.launch(launch);
    ++run_.kernel_invocations;
  }
  void input_arrived(uint64_t events) {
    if (HostClock* clock = backend_.host_clock()) {
      origin_cycle_ = clock->now_cycles();
      clock->input_arrived(events);
    }
  }
  uint64_t origin_cycle() const { return origin_cycle_; }

  // The host's stages on what the device returned, one event after another at the profile's
  // cost per event; each disparity event is timed where the host produces it.
  void host_work(size_t first_event, uint64_t origin_cycle) {
    HostClock* clock = backend_.host_clock();
    const double cycles_per_event =
        clock ? clock->host_figure(design_.device_stage == "levels"
                                       ? "host_disparity_ns_per_event"
                                       : "host_level_and_disparity_ns_per_event") *
                    clock->clock_mhz() / 1e3
              : 0;
    const uint64_t start = clock ? clock->now_cycles() : 0;
    const size_t count = run_.device_events.size() - first_event;
    for (size_t i = 0; i < count; ++i) {
      const size_t before = run_.disparities.size();
      const PixelEvent& e = run_.device_events[first_event + i];
      ++run_.device_events_per_camera[static_cast<size_t>(e.camera)];
      if (design_.device_stage == "levels")
        stages_.push_level(e, run_.disparities);
      else
        stages_.push(e, run_.disparities);
      if (!clock) continue;
      const auto at = start + uint64_t(std::llround(double(i + 1) * cycles_per_event));
      for (size_t k = before; k < run_.disparities.size(); ++k)
        clock->output_produced(origin_cycle, at);
    }
    if (clock) {
      clock->device_events_received(count);
      clock->spend_cycles(uint64_t(std::llround(double(count) * cycles_per_event)), "host work");
    }
    if (!outputs_.keep_device_events) run_.device_events.clear();
    if (outputs_.disparities) {
      disparities_ += run_.disparities.size();
      outputs_.disparities(run_.disparities);
      run_.disparities.clear();
    }
  }

  // Every disparity event, kept or streamed.
  uint64_t disparity_events() const { return disparities_ + run_.disparities.size(); }

 private:
  const SeedDesign& design_;
  KernelBackend& backend_;
  DesignRun& run_;
  const DesignOutputs& outputs_;
  HostStages stages_;
  uint64_t origin_cycle_ = 0;
  uint64_t disparities_ = 0;
};

namespace {

// One packet's invocation: its input over the bus, the launches, the output back, collected and
// handed to the host's stages.
void invoke(SeedHost& host, std::vector<int32_t>& input, std::vector<int32_t>& output,
            std::vector<KernelLaunch> launches, uint64_t input_events, bool paper_layout,
            Camera camera, DeviceTimeUnwrapper& device_times, DesignRun& run) {
  host.input_arrived(input_events);
  const uint64_t origin = host.origin_cycle();
  host.backend().transfer_to_device(input.size() * sizeof(int32_t));
  for (KernelLaunch& l : launches) host.launch(std::move(l));
  host.backend().finish();
  host.backend().transfer_from_device(output.size() * sizeof(int32_t));
  const size_t first = run.device_events.size();
  collect_device_events(output, paper_layout, camera, device_times, run.device_events);
  host.host_work(first, origin);
}

// Per packet, the left camera's events, then the right camera's: one invocation each, the very
// first one initialising (it resets both cameras' memories).
void simple_program(SeedHost& host, const SeedProgramInput& in, DesignRun& run) {
  std::vector<int32_t> input, output;
  do {
    const auto packet = in.packets.packet();
    for (Camera camera : {Camera::left, Camera::right}) {
      input.clear();
      for (const Event& e : packet) {
        if (e.camera != camera) continue;
        input.insert(input.end(),
                     {device_time(e.t_us), int32_t(e.x), int32_t(e.y), int32_t(e.polarity)});
      }
      const size_t events = input.size() / EVENT_STRIDE;
      output.assign(output_ints(events, in.params), 0);
      const bool first = in.packets.first() && camera == Camera::left;
      const bool last = in.packets.last();
      invoke(host, input, output,
             {task("polarityAggregatorOpenCLBlock",
                   {input_arg(input, "buffer"), int_arg(int32_t(events)), int_arg(in.deadline_us()),
                    output_arg(output, "out"), int_arg(int32_t(camera)), int_arg(first),
                    int_arg(last)})},
             events, true, camera, in.device_times, run);
    }
  } while (in.packets.next());
}

void pack3(const Event& e, std::vector<int32_t>& into) {
  into.push_back(device_time(e.t_us));
  into.push_back(PACK_XY(int32_t(e.x), int32_t(e.y)));
  into.push_back(PACK_PC(int32_t(e.polarity), int32_t(e.camera)));
}

// Per packet, both cameras' events merged, 3 ints each, into one invocation's buffers; the
// launches come from `launches_of(first, last, events, input, output)`.
template <typename LaunchesOf>
void merged_packets(SeedHost& host, const SeedProgramInput& in, DesignRun& run,
                    const LaunchesOf& launches_of) {
  std::vector<int32_t> input, output;
  do {
    const auto packet = in.packets.packet();
    input.clear();
    for (const Event& e : packet) pack3(e, input);
    output.assign(output_ints(packet.size(), in.params), 0);
    invoke(
        host, input, output,
        launches_of(in.packets.first(), in.packets.last(), int32_t(packet.size()), input, output),
        packet.size(), false, Camera::left, in.device_times, run);
  } while (in.packets.next());
}

// One invocation per packet.
void combined_program(SeedHost& host, const SeedProgramInput& in, DesignRun& run) {
  merged_packets(host, in, run,
                 [&](bool first, bool last, int32_t events, auto& input, auto& output) {
                   return std::vector{
                       task("combinedAggregatorOpenCLBlock",
                            {input_arg(input, "buffer"), int_arg(events), int_arg(in.deadline_us()),
                             output_arg(output, "out"), int_arg(first), int_arg(last)})};
                 });
}

// The aggregator and the level producer as two kernels on two queues joined by the channel
// ca2p: the device returns levels.
void channels_program(SeedHost& host, const SeedProgramInput& in, DesignRun& run) {
  merged_packets(
      host, in, run, [&](bool first, bool last, int32_t events, auto& input, auto& output) {
        const int32_t initialize = first, flush = last;
        return std::vector{
            task("combinedAggregator",
                 {input_arg(input, "buffer"), int_arg(events), int_arg(in.deadline_us()),
                  int_arg(initialize), int_arg(flush)}),
            task("combinedPixelProducer", {output_arg(output, "out"), int_arg(initialize)}, 1)};
      });
}

std::vector<std::byte> int4_bytes(int32_t a, int32_t b, int32_t c, int32_t d) {
  const int32_t v[4] = {a, b, c, d};
  std::vector<std::byte> bytes(sizeof v);
  std::memcpy(bytes.data(), v, sizeof v);
  return bytes;
}

// The whole stream through host pipes: one never-ending invocation, one host thread writing
// events (t, x, y, p | camera << 8) and the end event, the other reading aggregated events
// until the end packet.
void hostpipes_program(SeedHost& host, const SeedProgramInput& in, DesignRun& run) {
  KernelBackend& backend = host.backend();
  backend.bind_stream({"host_in", true, 16, {}, 0, {}});
  backend.bind_stream({"device_out", false, 16, {}, 0, {}});
  host.launch(task("polarityAggregatorOpenCLPipe",
                   {pipe_arg("host_in"), pipe_arg("device_out"), int_arg(in.deadline_us())}));
  backend.spawn_host([&] {
    do {
      for (const Event& e : in.packets.packet()) {
        backend.write_stream_value("host_in",
                                   int4_bytes(device_time(e.t_us), int32_t(e.x), int32_t(e.y),
                                              PACK_PC(int32_t(e.polarity), int32_t(e.camera))));
        host.input_arrived(1);
      }
    } while (in.packets.next());
    backend.write_stream_value("host_in", int4_bytes(END_MARK, END_MARK, END_MARK, END_MARK));
  });
  for (;;) {
    const KernelBackend::StreamValue got = backend.read_stream_value("device_out");
    int32_t record[AGG_STRIDE];
    std::memcpy(record, got.bytes.data(), sizeof record);
    if (record[0] == END_MARK) break;
    run.device_events.push_back(decode_device_event(record, false, Camera::left, in.device_times));
    host.host_work(run.device_events.size() - 1, got.origin_cycle);
  }
  backend.finish();
}

const SeedDesign seed_design_table[] = {
    {Design::simple,
     "stereo/simple.cl",
     {"polarityAggregatorOpenCLBlock"},
     "aggregated",
     false,
     1,
     simple_program},
    {Design::hostpipes,
     "stereo/hostpipes.cl",
     {"polarityAggregatorOpenCLPipe"},
     "aggregated",
     true,
     1,
     hostpipes_program},
    {Design::combined,
     "stereo/combined.cl",
     {"combinedAggregatorOpenCLBlock"},
     "aggregated",
     true,
     1,
     combined_program},
    {Design::channels,
     "stereo/channels.cl",
     {"combinedAggregator", "combinedPixelProducer"},
     "levels",
     true,
     2,
     channels_program},
};

}  // namespace

const SeedDesign& seed_design(Design design) {
  for (const SeedDesign& d : seed_design_table)
    if (d.design == design) return d;
  throw std::logic_error(fmt::format("design {} has no definition", design_name(design)));
}

DesignRun run_seed_design(Design design, KernelBackend& backend, EventPackets& packets,
                          const DeviceTimeWindow& window, const StereoParams& params,
                          const DesignOutputs& outputs) {
  const SeedDesign& definition = seed_design(design);
  DesignRun run;
  run.design = std::string(design_name(design));
  run.device_stage = std::string(definition.device_stage);
  run.canonical_order = definition.canonical_order;
  const auto start = std::chrono::steady_clock::now();
  SeedHost host(definition, backend, params, run, outputs);
  DeviceTimeUnwrapper device_times(window.first_us());
  const SeedProgramInput input{packets, params, device_times};
  backend.run_host([&] { definition.host_program(host, input, run); });
  run.backend = backend.wait();
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.counts.input_events = packets.input_events();
  run.counts.input_per_camera = packets.input_per_camera();
  run.counts.aggregated_events = run.device_events_per_camera[0] + run.device_events_per_camera[1];
  run.counts.disparity_events = host.disparity_events();
  return run;
}

}  // namespace threefold
