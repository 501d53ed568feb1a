#include "model_cycle/model_backend.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

#include "backends/kernel_arguments.hpp"
#include "cycle/board_profile.hpp"
#include "cycle/cycle_sim.hpp"
#include "cycle/latency_histogram.hpp"
#include "model_cycle/throughput_timeline.hpp"
#include "native/native_module.hpp"
#include "stereo/stereo_config.h"
#include "support/run_process.hpp"
#include "support/source_paths.hpp"

namespace threefold::model {
namespace {

class SeedModelBackend final : public ModelBackend, public HostClock {
 public:
  SeedModelBackend(const PortableProgram& program, const ModelOptions& options)
      : name_(program.file.stem().string()),
        options_(options),
        board_(load_board(options)),
        sim_(sim_options(options)),
        module_(load_kernel_module(threefold_source_dir() / "kernels" / program.file,
                                   program.defines, NativeBuild::timed)) {
    sim_.attach(module_);
    sim_.record_activity(options.timeline_bin_us);
    const double bytes_per_cycle =
        board_["global_memory_bandwidth_gbytes_per_s"] * 1e9 / (sim_.clock_mhz() * 1e6);
    sim_.set_global_bytes_per_cycle(bytes_per_cycle);
  }

  // --- the launch seam
  void bind_stream(const HostStream& stream) override {
    if (!stream.input.empty()) throw_unsupported("host pipe input given before the run");
    auto& pipe = pipes_[stream.name];
    pipe = std::make_unique<Pipe>();
    sim_.declare_host_pipe(&pipe->depth, stream.name, HOST_PIPE_DEPTH, stream.host_writes);
  }

  void launch(const KernelLaunch& launch) override {
    if (launch.range) throw_unsupported("an NDRange launch of a portability-header kernel");
    // Launches between two finish() calls run side by side, so each needs a queue of its own.
    if (!queues_running_.insert(launch.queue).second)
      throw_unsupported("two launches on one queue between finish() calls");
    charge(cycles_of_us(board_["kernel_launch_us"]), "kernel launches");
    if (running_launches_++ == 0) busy_since_cycle_ = sim_.now_cycles();
    using Entry = void(void**);
    auto* entry = module_->function<Entry>(("tf_launch." + launch.kernel).c_str());
    auto args = std::make_shared<NativeArguments>(
        launch.args, [this](const std::string& name) { return static_cast<void*>(pipe(name)); });
    sim_.launch(
        launch.kernel, [entry, args] { entry(args->pointers()); }, last_input_cycle_);
  }

  void finish() override {
    sim_.wait_kernels();
    if (running_launches_ > 0) kernel_active_cycles_ += sim_.now_cycles() - busy_since_cycle_;
    running_launches_ = 0;
    queues_running_.clear();
  }

  void transfer_to_device(uint64_t bytes) override {
    charge(pcie_cycles(bytes), "PCIe to the board");
  }
  void transfer_from_device(uint64_t bytes) override {
    charge(pcie_cycles(bytes), "PCIe from the board");
  }

  void write_stream_value(const std::string& name, std::span<const std::byte> value) override {
    sim_.wait_cycles(cycles_of_ns(board_["host_pipe_ns_per_word"]));
    sim_.host_write_bytes(pipe(name), value.data(), int(value.size()), sim_.now_cycles());
  }

  StreamValue read_stream_value(const std::string& name) override {
    const FifoEntry entry = sim_.host_read(pipe(name));
    charge(cycles_of_ns(board_["host_pipe_ns_per_word"]), "host pipe words");
    const auto* bytes = reinterpret_cast<const std::byte*>(entry.bytes);
    return {{bytes, bytes + sizeof entry.value}, entry.origin_cycle};
  }

  void run_host(const std::function<void()>& program) override {
    sim_.run(program);
    for (std::string& w : sim_.leftover_warnings())
      if (warnings_.size() < 20) warnings_.push_back(std::move(w));
  }
  void spawn_host(const std::function<void()>& thread) override { sim_.spawn_host(thread); }
  HostClock* host_clock() override { return this; }

  BackendResult wait() override {
    BackendResult result;
    for (const ChannelStats& c : sim_.channel_stats()) result.channel_max_fill[c.name] = c.max_fill;
    result.warnings = warnings_;
    result.cycles = sim_.cycles_since_start();
    result.clock_mhz = sim_.clock_mhz();
    return result;
  }

  // --- the host's clock
  uint64_t now_cycles() const override { return sim_.now_cycles(); }
  double clock_mhz() const override { return sim_.clock_mhz(); }
  double host_figure(const std::string& name) const override { return board_[name]; }
  void spend_cycles(uint64_t cycles, const std::string& what) override { charge(cycles, what); }
  void input_arrived(uint64_t events) override {
    last_input_cycle_ = sim_.now_cycles();
    timeline_.add_input(us_of(last_input_cycle_), events);
    sim_.wave_counter("host.input_events", input_seen_ += events);
  }
  void output_produced(uint64_t origin_cycle, uint64_t at_cycle) override {
    latencies_.add(at_cycle - origin_cycle);
    timeline_.add_disparity(us_of(at_cycle));
    sim_.wave_counter("host.disparity_events", ++disparities_);
  }
  void device_events_received(uint64_t events) override { device_events_ += events; }

  std::string execution_mode() const override {
    return fmt::format("cycle model (SystemC, {:.1f} MHz, board {})", sim_.clock_mhz(),
                       board_.name);
  }

  TimingReport report(uint64_t input_events) const override {
    TimingReport r;
    r.design = name_;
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
    if (latencies_.count() > 0) {
      r.latency_p50_cycles = latencies_.quantile_cycles(0.50);
      r.latency_p99_cycles = latencies_.quantile_cycles(0.99);
      r.latency_max_cycles = latencies_.max_cycles();
    }
    r.timeline_bin_us = timeline_.bin_us();
    r.timeline = timeline_.bins();
    r.warnings = warnings_;
    return r;
  }

  void write_waves(const std::filesystem::path& path) const override {
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    const std::string comment =
        fmt::format("threefold cycle model: design {}, {:.1f} MHz", name_, sim_.clock_mhz());
    if (path.extension() == ".fst") {
      // GTKWave's own converter (Debian's gtkwave package) turns the VCD into FST.
      auto vcd = path;
      vcd.replace_extension(".tmp.vcd");
      sim_.waves().write_vcd(vcd, comment);
      const std::vector<std::string> command{"vcd2fst", "-v", vcd.string(), "-f", path.string()};
      try {
        run_tool(fmt::format("{}: vcd2fst (is gtkwave installed?)", path.string()), command);
      } catch (...) {
        std::filesystem::remove(vcd);
        throw;
      }
      std::filesystem::remove(vcd);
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

  double us_of(uint64_t cycle) const { return double(cycle) / sim_.clock_mhz(); }

  // A host pipe as the kernels see it: a tf_channel {depth}, its address naming the FIFO.
  struct Pipe {
    int depth = HOST_PIPE_DEPTH;
  };
  void* pipe(const std::string& name) {
    const auto found = pipes_.find(name);
    if (found == pipes_.end())
      throw std::invalid_argument(fmt::format("model: host pipe {} was not bound", name));
    return &found->second->depth;
  }

  std::string name_;
  ModelOptions options_;
  BoardProfile board_;
  CycleSim sim_;
  std::shared_ptr<NativeModule> module_;
  std::map<std::string, std::unique_ptr<Pipe>> pipes_;
  std::map<std::string, uint64_t> host_cycles_;
  int running_launches_ = 0;
  std::set<int> queues_running_;  // the queues with a launch since the last finish()
  uint64_t busy_since_cycle_ = 0, last_input_cycle_ = 0;
  uint64_t kernel_active_cycles_ = 0, device_events_ = 0, disparities_ = 0, input_seen_ = 0;
  LatencyHistogram latencies_;
  ThroughputTimeline timeline_{options_.timeline_bin_us};
  std::vector<std::string> warnings_;
};

}  // namespace

std::unique_ptr<ModelBackend> make_model_backend(const PortableProgram& program,
                                                 const ModelOptions& options) {
  return std::make_unique<SeedModelBackend>(program, options);
}

}  // namespace threefold::model
