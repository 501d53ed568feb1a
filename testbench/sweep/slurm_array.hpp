#pragma once
// A sweep's points as a Slurm job array (sbatch --array, one point per task): a job script that
// runs `threefold sweep-point` for the task's point, submitted with --wait so the sweep gathers
// the results once the whole array has finished.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace threefold::sweep {

struct SlurmOptions {
  std::string partition;                 // --partition, when given
  std::string time_limit;                // --time, when given
  std::vector<std::string> sbatch_args;  // any other sbatch option, one per entry
};

// What sweep-point reads to find its point: the pending points' indices, one per line; task N
// runs the point on line N (SLURM_ARRAY_TASK_ID).
std::filesystem::path pending_list(const std::filesystem::path& out_dir);

// Runs `threefold` (this program) as `sweep-point SPEC --out OUT --pending LIST` in each task and
// waits for the array. Returns the job id; throws std::runtime_error with sbatch's output when
// the submission fails or a task failed.
std::string run_slurm_array(const std::filesystem::path& threefold,
                            const std::filesystem::path& spec, const std::filesystem::path& out_dir,
                            const std::vector<size_t>& pending, const SlurmOptions& options);

// `text` as one POSIX shell word (single-quoted), for the job script.
std::string shell_word(const std::string& text);

}  // namespace threefold::sweep
