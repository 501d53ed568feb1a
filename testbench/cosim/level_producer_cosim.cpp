#define SC_INCLUDE_DYNAMIC_PROCESSES
#include "cosim/level_producer_cosim.hpp"

#include <fmt/format.h>
#include <verilated.h>
#include <verilated_fst_sc.h>

#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <systemc>

#include "Vlevel_producer_128x128.h"
#include "Vlevel_producer_320x240.h"
#include "cycle/cycle_sim.hpp"
#include "designs/device_time.hpp"
#include "native/native_module.hpp"

namespace threefold::cosim {
namespace {

using model::CycleSim;
using model::FifoEntry;

// The ports of a verilated level producer, as signals the adapter drives and samples.
struct Pins {
  sc_core::sc_signal<bool> clk{"clk"}, reset{"reset"}, clear{"clear"}, clearing{"clearing"};
  sc_core::sc_signal<bool> in_valid{"in_valid"}, in_ready{"in_ready"};
  sc_core::sc_signal<bool> out_valid{"out_valid"}, out_ready{"out_ready"};
  sc_core::sc_signal<uint32_t> issue_interval{"issue_interval"};
  sc_core::sc_signal<uint32_t> in_t{"in_t"}, in_xy{"in_xy"}, in_value{"in_value"},
      in_camera{"in_camera"};
  sc_core::sc_signal<uint32_t> out_t{"out_t"}, out_xy{"out_xy"}, out_level{"out_level"},
      out_camera{"out_camera"};

  template <typename Rtl>
  void bind(Rtl& rtl) {
    rtl.clk(clk);
    rtl.reset(reset);
    rtl.clear(clear);
    rtl.clearing(clearing);
    rtl.issue_interval(issue_interval);
    rtl.in_valid(in_valid);
    rtl.in_ready(in_ready);
    rtl.in_t(in_t);
    rtl.in_xy(in_xy);
    rtl.in_value(in_value);
    rtl.in_camera(in_camera);
    rtl.out_valid(out_valid);
    rtl.out_ready(out_ready);
    rtl.out_t(out_t);
    rtl.out_xy(out_xy);
    rtl.out_level(out_level);
    rtl.out_camera(out_camera);
  }
};

// Moves ca2p values from the model's FIFO onto the RTL's ports, one clock cycle at a time, and
// stops clocking while the RTL is empty and the channel has nothing for it.
class Adapter {
 public:
  Adapter(CycleSim& sim, Pins& pins, const void* channel, DeviceTimeUnwrapper& times,
          CosimResult& result)
      : sim_(sim), pins_(pins), channel_(channel), times_(times), result_(result) {
    high_ps_ = sim.period_ps() / 2;
    low_ps_ = sim.period_ps() - high_ps_;
  }

  void cycle() {
    if (pending_) {
      pins_.in_t.write(uint32_t(pending_->value[0]));
      pins_.in_xy.write(uint32_t(pending_->value[1]));
      pins_.in_value.write(uint32_t(pending_->value[2]));
      pins_.in_camera.write(uint32_t(pending_->value[3]));
    }
    pins_.in_valid.write(pending_.has_value());
    // in_ready and the outputs are registered (or depend only on registers): as of the last edge.
    const bool took = pending_ && pins_.in_ready.read();
    const bool gave = pins_.out_valid.read();
    const int32_t t = int32_t(pins_.out_t.read()), xy = int32_t(pins_.out_xy.read());
    const int32_t level = int32_t(pins_.out_level.read()),
                  camera = int32_t(pins_.out_camera.read());
    if (pending_ || in_flight_ > 0) ++result_.rtl_busy_cycles;
    edge();
    if (took) {
      pending_.reset();
      ++in_flight_;
      ++result_.rtl_accepted;
    }
    if (gave) {
      --in_flight_;
      if (t == END_MARK) {
        end_seen_ = true;
      } else {
        PixelEvent e;
        e.x = uint16_t(UNPACK_X(xy));
        e.y = uint16_t(UNPACK_Y(xy));
        e.value = level;
        e.camera = camera == CAMERA_LEFT ? Camera::left : Camera::right;
        e.t_us = times_.full_time(e.camera, t);
        result_.level_events.push_back(e);
      }
    }
  }

  void edge() {
    pins_.clk.write(true);
    sc_core::wait(sc_core::sc_time(double(high_ps_), sc_core::SC_PS));
    pins_.clk.write(false);
    sc_core::wait(sc_core::sc_time(double(low_ps_), sc_core::SC_PS));
    ++result_.rtl_clocked_cycles;
  }

  void reset() {
    pins_.out_ready.write(true);
    pins_.reset.write(true);
    edge();
    edge();
    pins_.reset.write(false);
    edge();
  }

  void clear_frames() {
    pins_.clear.write(true);
    edge();
    pins_.clear.write(false);
    while (pins_.clearing.read()) {
      edge();
      ++result_.rtl_clear_cycles;
    }
  }

  // One invocation: until the end packet comes out of the RTL.
  void run_invocation() {
    end_seen_ = false;
    while (!end_seen_) {
      if (!pending_) pending_ = sim_.try_host_read(channel_);
      if (!pending_ && in_flight_ == 0) pending_ = sim_.host_read(channel_);
      cycle();
    }
  }

 private:
  CycleSim& sim_;
  Pins& pins_;
  const void* channel_;
  DeviceTimeUnwrapper& times_;
  CosimResult& result_;
  uint64_t high_ps_ = 0, low_ps_ = 0;
  std::optional<FifoEntry> pending_;
  int in_flight_ = 0;
  bool end_seen_ = false;
};

template <typename Rtl>
CosimResult run_with(std::span<const Event> events, const CosimOptions& options,
                     const char* rtl_name) {
  check_device_time_window(events, options.config.params.deadline_us);
  DeviceTimeUnwrapper device_times(events);
  CosimResult result;
  result.rtl_model = rtl_name;
  const auto start = std::chrono::steady_clock::now();
  model::CycleSimOptions sim_options;
  sim_options.clock_mhz = 0;  // the estimated fmax
  CycleSim sim(sim_options);
  const auto module =
      model::load_design_module("channels", options.config.defines(), model::NativeBuild::timed);
  sim.attach(module);
  const void* ca2p = module->symbol("ca2p");
  sim.declare_channel(ca2p, "ca2p");
  result.clock_mhz = sim.clock_mhz();

  Pins pins;
  Rtl rtl("level_producer");
  pins.bind(rtl);
  pins.issue_interval.write(uint32_t(options.issue_interval));
  std::unique_ptr<VerilatedFstSc> trace;
  if (!options.waves.empty()) Verilated::traceEverOn(true);
  sc_core::sc_start(sc_core::SC_ZERO_TIME);
  if (!options.waves.empty()) {
    trace = std::make_unique<VerilatedFstSc>();
    rtl.trace(trace.get(), 99);
    trace->open(options.waves.c_str());
  }

  const int deadline_us = int(options.config.params.deadline_us);
  const size_t per_packet = options.config.packet_events;
  const size_t packets = std::max<size_t>(1, (events.size() + per_packet - 1) / per_packet);
  std::vector<int32_t> input;
  Adapter adapter(sim, pins, ca2p, device_times, result);
  sim.run([&] {
    adapter.reset();
    for (size_t k = 0; k < packets; ++k) {
      const auto packet =
          events.subspan(k * per_packet, std::min(per_packet, events.size() - k * per_packet));
      input.clear();
      for (const Event& e : packet)
        input.insert(input.end(), {device_time(e.t_us), PACK_XY(int32_t(e.x), int32_t(e.y)),
                                   PACK_PC(int32_t(e.polarity), int32_t(e.camera))});
      const int initialize = k == 0, flush = k + 1 == packets;
      sim.launch(
          "combinedAggregator",
          [&, initialize, flush] {
            module->function<void(const int*, int, int, int, int)>("combinedAggregator")(
                input.data(), int(packet.size()), deadline_us, initialize, flush);
          },
          sim.now_cycles());
      // Both kernels start together: the RTL zeroes its frames while the aggregator zeroes its own.
      if (initialize) adapter.clear_frames();
      adapter.run_invocation();
      sim.wait_kernels();
      ++result.packets;
      if (options.packet_done) options.packet_done(result.packets, packets);
    }
  });
  if (trace) {
    trace->close();
    // SystemC keeps calling its trace files at every later sc_start (the model's run that
    // follows); this one must outlive the process's simulations.
    static std::unique_ptr<VerilatedFstSc> closed;
    closed = std::move(trace);
  }
  result.total_cycles = sim.cycles_since_start();
  for (const std::string& w : sim.leftover_warnings())
    throw std::runtime_error("co-simulation left data in a channel: " + w);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace

CosimResult run_level_producer_cosim(std::span<const Event> events, const CosimOptions& options) {
  if (options.issue_interval < 1 || options.issue_interval > 15)
    throw std::runtime_error(
        fmt::format("issue interval {}: the RTL takes 1 .. 15", options.issue_interval));
  const auto& p = options.config.params;
  if (p.width == 320 && p.height == 240)
    return run_with<Vlevel_producer_320x240>(events, options, "level_producer 320x240");
  if (p.width == 128 && p.height == 128)
    return run_with<Vlevel_producer_128x128>(events, options, "level_producer 128x128");
  throw std::runtime_error(fmt::format(
      "no verilated level producer for a {}x{} sensor (testbench/CMakeLists.txt builds 320x240 "
      "and 128x128; add a threefold_cosim_rtl line for another size)",
      p.width, p.height));
}

}  // namespace threefold::cosim
