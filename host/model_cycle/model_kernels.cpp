#include "model_cycle/model_kernels.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "cycle/board_profile.hpp"
#include "cycle/cycle_sim.hpp"
#include "backends/design_kernels.hpp"
#include "native/native_module.hpp"
#include "stereo/software_pipeline.hpp"

namespace threefold::model {
namespace {

struct Launch {
  const char* kernel;
  std::function<void()> body;
};

class SeedModelKernels final : public ModelKernels {
 public:
  SeedModelKernels(Design design, const KernelConfig& config, const ModelOptions& options)
      : design_(design),
        options_(options),
        board_(load_board(options)),
        sim_(sim_options(options)),
        module_(load_design_module(std::string(design_name(design)), config.defines(),
                                   NativeBuild::timed)),
        host_(config.params),
        deadline_us_(int(config.params.deadline_us)) {
    sim_.attach(module_);
    const double bytes_per_cycle =
        board_["global_memory_bandwidth_gbytes_per_s"] * 1e9 / (sim_.clock_mhz() * 1e6);
    sim_.set_global_bytes_per_cycle(bytes_per_cycle);
    host_ns_per_event_ = design == Design::channels
                             ? board_["host_disparity_ns_per_event"]
                             : board_["host_level_and_disparity_ns_per_event"];
  }

  void simple_aggregate(std::span<const int32_t> events, int scr, bool initialize, bool flush,
                        std::span<int32_t> out) override {
    packet(events,
           {{"polarityAggregatorOpenCLBlock",
             [&] {
               module_->function<void(const int*, int, int, int*, int, int, int)>(
                   "polarityAggregatorOpenCLBlock")(events.data(),
                                                    int(events.size() / EVENT_STRIDE), deadline_us_,
                                                    out.data(), scr, initialize, flush);
             }}},
           out, true, scr == CAMERA_LEFT ? Camera::left : Camera::right);
  }

  void combined_aggregate(std::span<const int32_t> events, bool initialize, bool flush,
                          std::span<int32_t> out) override {
    packet(events,
           {{"combinedAggregatorOpenCLBlock",
             [&] {
               module_->function<void(const int*, int, int, int*, int, int)>(
                   "combinedAggregatorOpenCLBlock")(events.data(),
                                                    int(events.size() / PACKED_EVENT_STRIDE),
                                                    deadline_us_, out.data(), initialize, flush);
             }}},
           out, false, Camera::left);
  }

  void channels_run(std::span<const int32_t> events, bool initialize, bool flush,
                    std::span<int32_t> out) override {
    packet(events,
           {{"combinedAggregator",
             [&] {
               module_->function<void(const int*, int, int, int, int)>("combinedAggregator")(
                   events.data(), int(events.size() / PACKED_EVENT_STRIDE), deadline_us_,
                   initialize, flush);
             }},
            {"combinedPixelProducer",
             [&] {
               module_->function<void(int*, int)>("combinedPixelProducer")(out.data(), initialize);
             }}},
           out, false, Camera::left);
  }

  void hostpipes_stream(std::span<const int32_t> events, std::span<int32_t> out) override {
    const void* in_pipe = &pipes_[0];
    const void* out_pipe = &pipes_[1];
    sim_.declare_host_pipe(in_pipe, "host_in", HOST_PIPE_DEPTH, true);
    sim_.declare_host_pipe(out_pipe, "device_out", HOST_PIPE_DEPTH, false);
    const uint64_t word_cycles = cycles_of_ns(board_["host_pipe_ns_per_word"]);
    sim_.run([&] {
      charge(cycles_of_us(board_["kernel_launch_us"]), "kernel launches");
      const uint64_t launched = sim_.now_cycles();
      sim_.launch(
          "polarityAggregatorOpenCLPipe",
          [&] {
            module_->function<void(const void*, const void*, int)>("polarityAggregatorOpenCLPipe")(
                in_pipe, out_pipe, deadline_us_);
          },
          0);
      sim_.spawn_host([&] {
        for (size_t i = 0; i + 4 <= events.size(); i += 4) {
          sim_.wait_cycles(word_cycles);
          count_input(sim_.now_cycles(), 1);
          sim_.host_write(in_pipe, Int4{events[i], events[i + 1], events[i + 2], events[i + 3]},
                          sim_.now_cycles());
        }
        sim_.wait_cycles(word_cycles);
        sim_.host_write(in_pipe, Int4{END_MARK, END_MARK, END_MARK, END_MARK}, sim_.now_cycles());
      });
      size_t n = 0;
      for (;;) {
        const FifoEntry entry = sim_.host_read(out_pipe);
        charge(word_cycles, "host pipe words");
        if (entry.value[0] == END_MARK) break;
        if (4 * n + 8 > out.size()) throw std::runtime_error("hostpipes: output buffer overflow");
        for (int k = 0; k < 4; ++k) out[4 * n + size_t(k)] = entry.value[k];
        ++n;
        PixelEvent e = device_event(entry.value);
        host_work({&e, 1}, entry.origin_cycle);
      }
      out[4 * n] = END_MARK;
      sim_.wait_kernels();
      kernel_active_cycles_ += sim_.now_cycles() - launched;
    });
    collect_warnings();
  }

  std::string execution_mode() const override {
    return fmt::format("cycle model (SystemC, {:.1f} MHz, board {})", sim_.clock_mhz(),
                       board_.name);
  }

  std::map<std::string, int> channel_max_fill() const override {
    std::map<std::string, int> fills;
    for (const ChannelStats& c : sim_.channel_stats()) fills[c.name] = c.max_fill;
    return fills;
  }

  TimingReport report(uint64_t input_events) const override {
    TimingReport r;
    r.design = std::string(design_name(design_));
    r.board = board_.name;
    r.clock_mhz = sim_.clock_mhz();
    r.estimated_fmax_mhz = sim_.estimated_fmax_mhz();
    r.total_cycles = sim_.cycles_since_start();
    r.kernel_active_cycles = kernel_active_cycles_;
    r.input_events = input_events;
    r.device_events = device_events_;
    r.disparity_events = disparities_;
    r.kernels = sim_.kernel_stats();
    r.channels = sim_.channel_stats();
    r.host_cycles = host_cycles_;
    if (!latencies_.empty()) {
      std::vector<uint64_t> sorted = latencies_;
      std::sort(sorted.begin(), sorted.end());
      auto at = [&](double q) { return sorted[size_t(q * double(sorted.size() - 1))]; };
      r.latency_p50_cycles = at(0.50);
      r.latency_p99_cycles = at(0.99);
      r.latency_max_cycles = sorted.back();
    }
    r.timeline_bin_us = options_.timeline_bin_us;
    const uint64_t bins = timeline_.empty() ? 0 : timeline_.rbegin()->first + 1;
    for (uint64_t bin = 0; bin < bins; ++bin) {
      const auto found = timeline_.find(bin);
      r.timeline.push_back({double(bin) * options_.timeline_bin_us,
                            found == timeline_.end() ? 0 : found->second.first,
                            found == timeline_.end() ? 0 : found->second.second});
    }
    r.warnings = warnings_;
    return r;
  }

  void write_waves(const std::filesystem::path& path) const override {
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    const std::string comment = fmt::format("threefold cycle model: design {}, {:.1f} MHz",
                                            design_name(design_), sim_.clock_mhz());
    if (path.extension() == ".fst") {
      // GTKWave's own converter (Debian's gtkwave package) turns the VCD into FST.
      auto vcd = path;
      vcd.replace_extension(".tmp.vcd");
      sim_.waves().write_vcd(vcd, comment);
      const std::string command =
          fmt::format("vcd2fst -v '{}' -f '{}' > /dev/null 2>&1", vcd.string(), path.string());
      const int status = std::system(command.c_str());
      std::filesystem::remove(vcd);
      if (status != 0)
        throw std::runtime_error(
            fmt::format("{}: vcd2fst failed (is gtkwave installed?)", path.string()));
    } else {
      sim_.waves().write_vcd(path, comment);
    }
    auto save = path;
    sim_.waves().write_gtkw(save.replace_extension(".gtkw"), path.filename().string());
  }

 private:
  static BoardProfile load_board(const ModelOptions& options) {
    BoardProfile board = BoardProfile::load(options.board);
    for (const std::string& o : options.board_overrides) board.override_with(o);
    return board;
  }

  static CycleSimOptions sim_options(const ModelOptions& options) {
    CycleSimOptions s;
    s.clock_mhz = options.clock_mhz;
    s.depth_overrides = options.depths;
    s.record_waves = !options.waves.empty();
    return s;
  }

  uint64_t cycles_of_ns(double ns) const {
    return uint64_t(std::llround(ns * sim_.clock_mhz() / 1e3));
  }
  uint64_t cycles_of_us(double us) const { return uint64_t(std::llround(us * sim_.clock_mhz())); }
  uint64_t pcie_cycles(size_t bytes) const {
    return cycles_of_us(board_["pcie_latency_us"]) +
           cycles_of_ns(double(bytes) / board_["pcie_bandwidth_gbytes_per_s"]);
  }

  void charge(uint64_t cycles, const std::string& what) {
    sim_.wait_cycles(cycles);
    host_cycles_[what] += cycles;
  }

  void count_input(uint64_t cycle, uint64_t events) {
    timeline_[bin_of(cycle)].first += events;
    sim_.wave_counter("host.input_events", input_seen_ += events);
  }

  uint64_t bin_of(uint64_t cycle) const {
    return uint64_t(double(cycle) / sim_.clock_mhz() / options_.timeline_bin_us);
  }

  PixelEvent device_event(Int4 v) const {
    PixelEvent e;
    e.t_us = v[0];
    e.x = uint16_t(UNPACK_X(v[1]));
    e.y = uint16_t(UNPACK_Y(v[1]));
    e.value = v[2];
    e.camera = v[3] == CAMERA_LEFT ? Camera::left : Camera::right;
    return e;
  }

  // The host's stages on what the device returned, one event after another at the profile's
  // cost; each disparity event is timed where the host produces it.
  void host_work(std::span<const PixelEvent> events, uint64_t origin_cycle) {
    const double cycles_per_event = host_ns_per_event_ * sim_.clock_mhz() / 1e3;
    const uint64_t start = sim_.now_cycles();
    for (size_t i = 0; i < events.size(); ++i) {
      scratch_.clear();
      if (design_ == Design::channels)
        host_.push_level(events[i], scratch_);
      else
        host_.push(events[i], scratch_);
      const auto at = start + uint64_t(std::llround(double(i + 1) * cycles_per_event));
      for (size_t k = 0; k < scratch_.size(); ++k) {
        latencies_.push_back(at - origin_cycle);
        ++timeline_[bin_of(at)].second;
      }
      disparities_ += scratch_.size();
    }
    device_events_ += events.size();
    charge(uint64_t(std::llround(double(events.size()) * cycles_per_event)), "host work");
    sim_.wave_counter("host.disparity_events", disparities_);
  }

  void packet(std::span<const int32_t> input, const std::vector<Launch>& launches,
              std::span<int32_t> out, bool paper_layout, Camera camera) {
    sim_.run([&] {
      const uint64_t origin = sim_.now_cycles();
      count_input(origin,
                  input.size() / (design_ == Design::simple ? EVENT_STRIDE : PACKED_EVENT_STRIDE));
      charge(pcie_cycles(input.size_bytes()), "PCIe to the board");
      uint64_t first_launch = 0;
      for (const Launch& l : launches) {
        charge(cycles_of_us(board_["kernel_launch_us"]), "kernel launches");
        if (&l == &launches.front()) first_launch = sim_.now_cycles();
        sim_.launch(l.kernel, l.body, origin);
      }
      sim_.wait_kernels();
      kernel_active_cycles_ += sim_.now_cycles() - first_launch;
      charge(pcie_cycles(out.size_bytes()), "PCIe from the board");
      packet_events_.clear();
      collect_device_events(out, paper_layout, camera, packet_events_);
      host_work(packet_events_, origin);
      sim_.wave_counter("host.packets", ++packets_);
    });
    collect_warnings();
  }

  void collect_warnings() {
    for (std::string& w : sim_.leftover_warnings()) {
      if (warnings_.size() < 20) warnings_.push_back(std::move(w));
    }
  }

  Design design_;
  ModelOptions options_;
  BoardProfile board_;
  CycleSim sim_;
  std::shared_ptr<NativeModule> module_;
  HostStages host_;
  int deadline_us_;
  double host_ns_per_event_ = 0;
  int pipes_[2] = {HOST_PIPE_DEPTH, HOST_PIPE_DEPTH};  // the host pipes' tf_channel {depth}
  std::map<std::string, uint64_t> host_cycles_;
  uint64_t kernel_active_cycles_ = 0, device_events_ = 0, disparities_ = 0;
  uint64_t packets_ = 0, input_seen_ = 0;
  std::vector<uint64_t> latencies_;
  std::map<uint64_t, std::pair<uint64_t, uint64_t>> timeline_;
  std::vector<PixelEvent> packet_events_;
  std::vector<DisparityEvent> scratch_;
  std::vector<std::string> warnings_;
};

}  // namespace

std::unique_ptr<ModelKernels> make_model_kernels(Design design, const KernelConfig& config,
                                                 const ModelOptions& options) {
  return std::make_unique<SeedModelKernels>(design, config, options);
}

}  // namespace threefold::model
