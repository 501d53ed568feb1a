#pragma once
// A testbench file's host program, through the launch seam: fills the buffers, binds the host
// pipes and io channels, launches the kernels, waits, and collects what the kernels wrote.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "backends/kernel_backend.hpp"
#include "file/testbench_file.hpp"

namespace threefold::model {
struct SdkProgram;
}

namespace threefold::testbench {

struct TestbenchRun {
  std::string target;
  std::string execution_mode;
  std::map<std::string, std::vector<std::byte>> buffers;  // after the run, by name
  BackendResult result;
  double wall_s = 0;
};

// The launches as the seam takes them, checked against the program (check_against_program must
// have run). Fills `buffers` first.
void fill_buffers(Testbench& testbench, std::map<std::string, std::vector<std::byte>>& buffers);

// Throws TestbenchError for what only shows at run time (an `into` stream that got fewer values
// than its buffer's count), and what the backend throws (deadlock, timeout).
TestbenchRun run_testbench(Testbench& testbench, const model::SdkProgram& program,
                           KernelBackend& backend, const std::string& target);

}  // namespace threefold::testbench
