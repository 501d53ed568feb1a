// threefold convert: between DAT (both layouts), EVT 2.0/3.0 (read only), text and CSV.
#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <optional>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "io/event_writer.hpp"
#include "io/open_reader.hpp"
#include "io/stereo_source.hpp"

namespace threefold::cli {
namespace {

struct ConvertArgs {
  std::filesystem::path input, output;
  std::filesystem::path left, right;
  std::string to;
  std::string camera;  // "", "left" or "right"
  ReadOptions read;
};

void run_convert(const ConvertArgs& args) {
  std::optional<StreamFormat> format;
  if (!args.to.empty()) {
    format = parse_stream_format(args.to);
    if (!format)
      throw CLI::ValidationError("--to", "expected dat, dat-cd, dat-legacy, text or csv");
  } else {
    format = format_for_extension(args.output);
    if (!format)
      throw CLI::ValidationError(
          "--to",
          fmt::format("cannot tell the output format from '{}'; pass --to", args.output.string()));
  }

  const bool pair = !args.left.empty();
  std::unique_ptr<EventReader> mono;
  std::optional<StereoSource> stereo;
  if (pair) {
    stereo.emplace(StereoSource::open_pair(args.left, args.right, args.read));
  } else {
    mono = open_reader(args.input, args.read);
    if (mono->header().has_camera_column)
      stereo.emplace(StereoSource::from_single(std::move(mono)));
  }
  const StreamHeader& in_header = stereo ? stereo->readers()[0]->header() : mono->header();
  const bool text_out = *format == StreamFormat::text;
  std::optional<Camera> only;
  if (!args.camera.empty()) only = args.camera == "left" ? Camera::left : Camera::right;
  if (stereo && !text_out && !only) {
    throw CLI::ValidationError("--camera",
                               fmt::format("stereo input, but {} holds one camera: pass "
                                           "--camera left or --camera right",
                                           stream_format_name(*format)));
  }

  WriteOptions write;
  write.width = in_header.width.value_or(0);
  write.height = in_header.height.value_or(0);
  write.camera_column = text_out && stereo && !only;
  write.ground_truth_column = write.camera_column && in_header.has_ground_truth;
  auto writer = open_writer(args.output, *format, write);
  CreatedFiles created;  // a failed conversion leaves no file behind
  created.add(args.output);

  uint64_t written = 0;
  EventChunk chunk, selected;
  auto emit = [&](EventChunk& c) {
    if (!only) {
      writer->write(c.events, c.ground_truth);
      written += c.events.size();
      return;
    }
    selected.clear();
    for (size_t i = 0; i < c.events.size(); ++i) {
      if (c.events[i].camera != *only) continue;
      Event e = c.events[i];
      e.camera = Camera::left;
      selected.events.push_back(e);
      if (!c.ground_truth.empty()) selected.ground_truth.push_back(c.ground_truth[i]);
    }
    writer->write(selected.events, selected.ground_truth);
    written += selected.events.size();
  };
  if (stereo) {
    while (stereo->read(chunk)) emit(chunk);
    for (const EventReader* reader : stereo->readers()) report_reading(reader->summary());
  } else {
    while (mono->read(chunk)) emit(chunk);
    report_reading(mono->summary());
  }
  writer->finish();
  created.commit();
  fmt::print("{}: wrote {} events as {}\n", args.output.string(), with_commas(written),
             stream_format_name(*format));
}

}  // namespace

void add_convert_command(CLI::App& app) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* cmd = app.add_subcommand(
      "convert",
      "Convert an event file to DAT (CD or legacy layout), text or CSV. The input format is\n"
      "sniffed from its content; the output format comes from --to or OUT's extension\n"
      "(.dat = CD layout, .txt, .csv). Stereo input keeps its camera column in text output;\n"
      "for DAT and CSV choose one camera with --camera.\n"
      "Examples:\n"
      "  threefold convert gen41_1280x720.evt3.raw out.dat\n"
      "  threefold convert --to dat-legacy --camera left stereo.txt left.dat\n"
      "  threefold convert --left l.dat --right r.dat - merged.txt");
  cmd->add_option("input", args->input, "Input event file ('-' with --left/--right)")->required();
  cmd->add_option("output", args->output, "Output file")->required();
  cmd->add_option("--to", args->to, "Output format: dat (= dat-cd), dat-legacy, text, csv");
  cmd->add_option("--camera", args->camera, "Keep only this camera of stereo input")
      ->check(CLI::IsMember({"left", "right"}));
  cmd->add_option("--left", args->left, "Left camera file (stereo pair input)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--right", args->right, "Right camera file (stereo pair input)")
      ->check(CLI::ExistingFile);
  add_read_options(*cmd, args->read);
  cmd->callback([args] {
    if (args->left.empty() != args->right.empty())
      throw CLI::ValidationError("--left/--right", "give both a left and a right file");
    if (args->left.empty() && !std::filesystem::exists(args->input))
      throw CLI::ValidationError("input", fmt::format("{}: no such file", args->input.string()));
    run_convert(*args);
  });
}

}  // namespace threefold::cli
