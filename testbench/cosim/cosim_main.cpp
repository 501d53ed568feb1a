// threefold-cosim: the channels design with its level producer as RTL (Verilator) against the
// golden build, and the RTL's cycles beside the cycle model's prediction for the same kernel.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/cli_support.hpp"
#include "cli/progress_line.hpp"
#include "cli/stereo_options.hpp"
#include "cosim/cosim_verdict.hpp"
#include "cosim/level_producer_cosim.hpp"
#include "cosim/rtl_area.hpp"
#include "designs/design_runner.hpp"
#include "io/stream_error.hpp"

namespace threefold::cosim {
namespace {

struct Args {
  std::vector<std::filesystem::path> inputs;
  std::string design = "channels";
  CosimOptions options;
  ReadOptions read;
  bool compare_model = true;
  double tolerance = 0.10;
  bool area = false;
};

// A GTKWave save file laying out the RTL's handshakes, pipeline and frame port.
void write_level_producer_gtkw(const std::filesystem::path& path, const std::string& dumpfile,
                               const StereoParams& params) {
  int address_bits = 0;  // the RTL's AW: $clog2(NUM_SCR * IMG_W * IMG_H)
  while ((uint64_t(1) << address_bits) < uint64_t(NUM_SCR) * params.width * params.height)
    ++address_bits;
  const std::string address = "s2_address[" + std::to_string(address_bits - 1) + ":0]";
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
  out << "[*] threefold RTL co-simulation: level producer\n[dumpfile] \"" << dumpfile
      << "\"\n[timestart] 0\n[size] 1600 900\n[signals_width] 320\n";
  const char* groups[][2] = {{"clock and control", "clk reset clear clearing issue_interval[3:0]"},
                             {"input (ca2p): valid/ready",
                              "in_valid in_ready in_t[31:0] in_xy[31:0] in_value[31:0] "
                              "in_camera[31:0]"},
                             {"pipeline: stage 2 and forwarding",
                              "s2_valid ADDRESS read_word[31:0] last_valid "
                              "last_level[31:0]"},
                             {"output: level events",
                              "out_valid out_ready out_t[31:0] out_xy[31:0] out_level[31:0] "
                              "out_camera[31:0]"}};
  for (const auto& [title, signals] : groups) {
    out << "@200\n-" << title << "\n@24\n";
    std::istringstream names(signals);
    for (std::string name; names >> name;)
      out << "level_producer.level_producer." << (name == "ADDRESS" ? address : name) << "\n";
  }
}

int run(Args& args) {
  if (args.area) {
    if (args.read.width) args.options.config.params.width = *args.read.width;
    if (args.read.height) args.options.config.params.height = *args.read.height;
    print_area_comparison(args.options.config);
    return 0;
  }
  if (args.options.waves.has_parent_path())
    std::filesystem::create_directories(args.options.waves.parent_path());
  auto recording = load_stereo_recording(args.inputs, args.read);
  cli::report_reading(recording.reads);
  cli::adopt_sensor_size(recording.sensor_size(), args.options.config.params);
  // The co-simulation first: its RTL module must exist before SystemC's first sc_start.
  cli::ProgressLine progress("packets");
  args.options.packet_done = [&](uint64_t done, uint64_t total) {
    progress.set_total(total);
    progress.update(done);
  };
  const CosimResult cosim = run_level_producer_cosim(recording.events, args.options);
  progress.clear();

  RunSpec spec;
  spec.design = "channels";
  spec.config = args.options.config;
  spec.target = Target::golden;
  const RunOutcome golden = run_design(spec, recording.events);
  const auto& expected = golden.run.device_events;
  size_t first_difference = 0;
  while (first_difference < std::min(expected.size(), cosim.level_events.size()) &&
         expected[first_difference] == cosim.level_events[first_difference])
    ++first_difference;
  CosimVerdict verdict;
  verdict.events_identical = expected == cosim.level_events;
  verdict.tolerance = args.tolerance;
  const bool identical = verdict.events_identical;

  fmt::print("threefold cosim: design channels, {} input events, RTL {} at II {}, {:.1f} MHz\n",
             cli::with_commas(recording.events.size()), cosim.rtl_model,
             args.options.issue_interval, cosim.clock_mhz);
  fmt::print("  level events       {} (golden {}): {}\n",
             cli::with_commas(cosim.level_events.size()), cli::with_commas(expected.size()),
             identical ? "bit-identical to golden"
                       : fmt::format("DIFFER from golden at event {}", first_difference));
  fmt::print("  invocations        {} (combinedAggregator in the cycle model, the RTL producer)\n",
             cosim.packets);
  fmt::print("  modelled time      {} cycles ({:.3f} ms)\n", cosim.total_cycles,
             double(cosim.total_cycles) / cosim.clock_mhz / 1e3);
  const uint64_t rtl_cycles = cosim.rtl_busy_cycles + cosim.rtl_clear_cycles;
  fmt::print(
      "  RTL level producer {} busy cycles + {} clearing the frames = {} cycles for {} "
      "packets ({:.3f} busy cycles per packet)\n",
      cosim.rtl_busy_cycles, cosim.rtl_clear_cycles, rtl_cycles, cosim.rtl_accepted,
      double(cosim.rtl_busy_cycles) / double(std::max<uint64_t>(1, cosim.rtl_accepted)));
  if (args.compare_model) {
    spec.target = Target::model;
    const RunOutcome modelled = run_design(spec, recording.events);
    for (const auto& k : modelled.timing->kernels) {
      if (k.name != "combinedPixelProducer") continue;
      verdict.rtl_over_model_cycles = double(rtl_cycles) / double(k.busy_cycles);
      fmt::print(
          "  cycle model        combinedPixelProducer busy {} cycles: RTL / model = {:.3f} "
          "({}within {:.0f}%)\n",
          k.busy_cycles, *verdict.rtl_over_model_cycles,
          verdict.cycles_within_tolerance() ? "" : "NOT ", verdict.tolerance * 100);
    }
  }
  fmt::print(
      "  speed              {:.0f} input events/s, {:.0f} kernel cycles/s, {:.0f} RTL "
      "cycles/s ({:.3f} s wall)\n",
      double(recording.events.size()) / cosim.wall_s, double(cosim.total_cycles) / cosim.wall_s,
      double(cosim.rtl_clocked_cycles) / cosim.wall_s, cosim.wall_s);
  if (!args.options.waves.empty()) {
    auto save = args.options.waves;
    save.replace_extension(".gtkw");
    write_level_producer_gtkw(save, args.options.waves.filename().string(),
                              args.options.config.params);
    fmt::print("wrote {} and {} (open with: gtkwave -a {} {})\n", args.options.waves.string(),
               save.string(), save.string(), args.options.waves.string());
  }
  return int(verdict.status());
}

}  // namespace
}  // namespace threefold::cosim

int main(int argc, char** argv) {
  using namespace threefold;
  CLI::App app{
      "threefold-cosim: the channels design co-simulated with its level producer as RTL\n"
      "(rtl/level_producer.sv, verilated into SystemC) fed by the cycle model of\n"
      "combinedAggregator through the ca2p channel; compares the level events with the golden\n"
      "build bit for bit and the RTL's cycles with the cycle model's prediction.\n"
      "Exit status: 0 identical (and the RTL's cycles within --tolerance of the model's), 1 "
      "error,\n"
      "2 bad command line, 3 the outputs differ, 4 the cycles differ beyond --tolerance.\n"
      "Examples:\n"
      "  threefold-cosim build/scene/left.dat build/scene/right.dat\n"
      "  threefold-cosim --area\n"
      "  threefold-cosim --rtl-ii 4 --waves waveforms/level_producer.fst --left-camera 1 \\\n"
      "      --sensor 128x128 nstlogo_disp12-8-3.stereo.txt"};
  cosim::Args args;
  app.add_flag("--area", args.area,
               "Only the area check: yosys's LUTs and registers for the RTL beside the "
               "estimator's figures (at --sensor, default 320x240)");
  app.add_option("inputs", args.inputs, "LEFT RIGHT, or one stereo file")
      ->expected(1, 2)
      ->check(CLI::ExistingFile);
  app.add_option("--design", args.design, "The design (only channels has an RTL block)")
      ->check(CLI::IsMember({"channels"}))
      ->default_str("channels");
  app.add_option("--rtl-ii", args.options.issue_interval,
                 "The RTL producer's II: 1 is its design point; 4 is what the estimator gives "
                 "the kernel's loop")
      ->default_val(1)
      ->check(CLI::Range(1, 15));
  app.add_option("--waves", args.options.waves, "Write an FST of the RTL's signals");
  app.add_flag("!--no-model", args.compare_model, "Skip the cycle model's run of the kernel");
  app.add_option("--tolerance", args.tolerance,
                 "Largest relative difference of the RTL's cycles from the model's (exit 4 "
                 "beyond it)")
      ->default_val(0.10)
      ->check(CLI::Range(0.0, 10.0));
  cli::add_stereo_options(app, args.options.config.params);
  cli::add_read_options(app, args.read);
  try {
    app.parse(argc, argv);
    if (!args.area && args.inputs.empty()) throw CLI::RequiredError("inputs");
    return cosim::run(args);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "threefold-cosim: {}\n", e.what());
    return 1;
  }
}
