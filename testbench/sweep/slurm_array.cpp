#include "sweep/slurm_array.hpp"

#include <fmt/format.h>

#include <fstream>
#include <stdexcept>

#include "support/run_process.hpp"

namespace threefold::sweep {

std::filesystem::path pending_list(const std::filesystem::path& out_dir) {
  return out_dir / "slurm" / "pending.txt";
}

std::string shell_word(const std::string& text) {
  std::string word = "'";
  for (const char c : text) word += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return word + "'";
}

std::string run_slurm_array(const std::filesystem::path& threefold,
                            const std::filesystem::path& spec, const std::filesystem::path& out_dir,
                            const std::vector<size_t>& pending, const SlurmOptions& options) {
  const std::filesystem::path folder = std::filesystem::absolute(out_dir) / "slurm";
  std::filesystem::create_directories(folder);
  {
    std::ofstream list(pending_list(std::filesystem::absolute(out_dir)));
    for (const size_t index : pending) list << index << "\n";
    if (!list) throw std::runtime_error(fmt::format("{}: cannot write", folder.string()));
  }
  const std::filesystem::path script = folder / "sweep.sbatch";
  {
    // The task's point comes from SLURM_ARRAY_TASK_ID, which sweep-point reads itself: the
    // script expands nothing, every word is quoted.
    std::ofstream out(script);
    out << "#!/bin/sh\n"
        << "# threefold sweep: one point per array task (generated; resubmitted by the sweep)\n"
        << "exec " << shell_word(std::filesystem::absolute(threefold).string()) << " sweep-point "
        << shell_word(std::filesystem::absolute(spec).string()) << " --out "
        << shell_word(std::filesystem::absolute(out_dir).string()) << " --pending "
        << shell_word(pending_list(std::filesystem::absolute(out_dir)).string()) << "\n";
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write", script.string()));
  }
  std::vector<std::string> argv{"sbatch",
                                "--wait",
                                "--parsable",
                                fmt::format("--array=0-{}", pending.size() - 1),
                                "--job-name=threefold-sweep",
                                "--output=" + (folder / "task-%a.log").string()};
  if (!options.partition.empty()) argv.push_back("--partition=" + options.partition);
  if (!options.time_limit.empty()) argv.push_back("--time=" + options.time_limit);
  argv.insert(argv.end(), options.sbatch_args.begin(), options.sbatch_args.end());
  argv.push_back(script.string());
  const ProcessResult result = run_process(argv);
  std::string job = result.output;
  while (!job.empty() && (job.back() == '\n' || job.back() == '\r')) job.pop_back();
  if (const size_t newline = job.rfind('\n'); newline != std::string::npos)
    job = job.substr(newline + 1);
  if (!result.ok())
    throw std::runtime_error(
        fmt::format("{} ({}):\n{}", command_line_text(argv), result.status_text(), result.output));
  return job;
}

}  // namespace threefold::sweep
