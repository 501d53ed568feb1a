#include "cli/testbench_commands.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cycle/cycle_sim.hpp"
#include "file/testbench_file.hpp"
#include "frontend/sdk_frontend.hpp"
#include "golden/sdk_golden_backend.hpp"
#include "model_cycle/sdk_model_backend.hpp"
#include "runner/testbench_run.hpp"
#include "runtime/thread_runtime.hpp"
#include "support/content_hash.hpp"
#include "support/text_file.hpp"

namespace threefold::cli {
namespace {

using testbench::Testbench;
using testbench::TestbenchRun;

[[noreturn]] void exit_with(TestbenchStatus status) { throw ExitStatus{int(status)}; }

std::unique_ptr<KernelBackend> make_backend(const std::string& target, const Testbench& tb,
                                            const TestbenchCommand& command) {
  const model::SdkSource source{tb.kernel_files.front(), tb.defines, tb.include_dirs};
  if (target == "golden" || target == "ir")
    return make_sdk_thread_backend(source, target == "ir",
                                   std::chrono::milliseconds(command.timeout_s * 1000));
  if (target == "model") return make_sdk_model_backend(source, {command.clock_mhz, tb.depths});
  throw std::invalid_argument(fmt::format(
      "target {}: a testbench runs on golden, ir or model (pocl: not supported yet for users' "
      "kernel files)",
      target));
}

const testbench::BufferSpec& spec_of(const Testbench& tb, const std::string& name) {
  return *tb.buffer(name);
}

// "out[3] = 7 (golden) vs 9 (model)": the first element that differs.
std::string first_difference(const Testbench& tb, const std::string& name,
                             const std::vector<std::byte>& a, const std::vector<std::byte>& b,
                             const std::string& target_a, const std::string& target_b) {
  const testbench::ElementType& type = spec_of(tb, name).type;
  const size_t element = size_t(type.bytes());
  if (a.size() != b.size())
    return fmt::format("{}: {} bytes ({}) vs {} bytes ({})", name, a.size(), target_a, b.size(),
                       target_b);
  for (size_t at = 0; at < a.size(); ++at) {
    if (a[at] == b[at]) continue;
    const size_t index = at / element;
    auto show = [&](const std::vector<std::byte>& bytes) {
      std::string lanes;
      const size_t lane_bytes = size_t(type.scalar_bytes());
      for (int lane = 0; lane < type.lanes; ++lane) {
        const size_t offset = index * element + size_t(lane) * lane_bytes;
        int64_t value = 0;
        std::memcpy(&value, bytes.data() + offset, std::min<size_t>(lane_bytes, 8));
        if (type.is_float() && lane_bytes == 4) {
          float f;
          std::memcpy(&f, bytes.data() + offset, 4);
          lanes += fmt::format("{}{}", lane ? ", " : "", f);
        } else if (type.is_float()) {
          double d;
          std::memcpy(&d, bytes.data() + offset, 8);
          lanes += fmt::format("{}{}", lane ? ", " : "", d);
        } else {
          if (type.is_signed() && lane_bytes < 8) {
            const int shift = int(64 - 8 * lane_bytes);
            value = int64_t(uint64_t(value) << shift) >> shift;
          }
          lanes += fmt::format("{}{}", lane ? ", " : "", value);
        }
      }
      return type.lanes > 1 ? "(" + lanes + ")" : lanes;
    };
    return fmt::format("{}[{}] = {} ({}) vs {} ({})", name, index, show(a), target_a, show(b),
                       target_b);
  }
  return "";
}

void write_dump(const Testbench& tb, const testbench::DumpSpec& dump,
                const std::vector<std::byte>& bytes) {
  std::ofstream out(dump.file, std::ios::binary);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write {}", dump.place.str(),
                                                 dump.file.string()));
  if (dump.file.extension() != ".csv") {
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    return;
  }
  const testbench::ElementType& type = spec_of(tb, dump.buffer).type;
  const size_t element = size_t(type.bytes()), lane_bytes = size_t(type.scalar_bytes());
  for (size_t index = 0; index * element < bytes.size(); ++index) {
    for (int lane = 0; lane < type.lanes; ++lane) {
      const std::byte* p = bytes.data() + index * element + size_t(lane) * lane_bytes;
      if (lane) out << ',';
      if (type.is_float() && lane_bytes == 4) {
        float f;
        std::memcpy(&f, p, 4);
        out << fmt::format("{}", f);
      } else if (type.is_float()) {
        double d;
        std::memcpy(&d, p, 8);
        out << fmt::format("{}", d);
      } else {
        uint64_t raw = 0;
        std::memcpy(&raw, p, lane_bytes);
        if (type.is_signed() && lane_bytes < 8) {
          const int shift = int(64 - 8 * lane_bytes);
          out << (int64_t(raw << shift) >> shift);
        } else if (type.is_signed()) {
          out << int64_t(raw);
        } else {
          out << raw;
        }
      }
    }
    out << '\n';
  }
}

}  // namespace

void run_testbench_command(const TestbenchCommand& command, bool verify) {
  Testbench tb = testbench::read_testbench(command.testbench);
  const model::SdkSource source{tb.kernel_files.front(), tb.defines, tb.include_dirs};
  const model::SdkModule parsed = model::compile_sdk_source(source);
  testbench::check_against_program(tb, parsed.program);
  fmt::print("testbench {} ({} launch{}, kernel file {})\n", command.testbench.filename().string(),
             tb.launches.size(), tb.launches.size() == 1 ? "" : "es",
             tb.kernel_files.front().filename().string());

  std::vector<TestbenchRun> runs;
  nlohmann::json json = {{"testbench", command.testbench.string()}, {"targets", nlohmann::json::array()}};
  for (const std::string& target : command.targets) {
    std::unique_ptr<KernelBackend> backend = make_backend(target, tb, command);
    TestbenchRun run;
    try {
      run = testbench::run_testbench(tb, parsed.program, *backend, target);
    } catch (const runtime::DeadlockError& e) {
      fmt::print("{}: DEADLOCK\n{}\n", target, e.what());
      exit_with(TestbenchStatus::deadlock);
    } catch (const model::DeadlockError& e) {
      fmt::print("{}: DEADLOCK\n{}", target, e.what());
      exit_with(TestbenchStatus::deadlock);
    } catch (const runtime::TimeoutError& e) {
      fmt::print("{}: TIMEOUT\n{}\n", target, e.what());
      std::fflush(stdout);
      std::_Exit(int(TestbenchStatus::timeout));  // a spinning kernel thread cannot be joined
    }
    fmt::print("{}: {}\n", target, run.execution_mode);
    // Only what does not depend on the machine is printed (wall times go to --json): the
    // output is a golden file's. Fills on golden and ir depend on how threads interleave.
    if (target == "model") {
      fmt::print("  modelled         {} cycles at {:.1f} MHz = {:.3f} us\n", run.result.cycles,
                 run.result.clock_mhz, double(run.result.cycles) / run.result.clock_mhz);
      for (const auto& [channel, fill] : run.result.channel_max_fill)
        fmt::print("  channel {:<10} max fill {}\n", channel, fill);
    }
    for (const std::string& warning : run.result.warnings) fmt::print("  warning: {}\n", warning);
    nlohmann::json target_json = {{"target", target},
                                  {"execution_mode", run.execution_mode},
                                  {"wall_s", run.wall_s},
                                  {"warnings", run.result.warnings},
                                  {"channel_max_fill", run.result.channel_max_fill}};
    if (target == "model") {
      target_json["cycles"] = run.result.cycles;
      target_json["clock_mhz"] = run.result.clock_mhz;
    }
    for (const std::string& name : tb.compare) {
      const auto& bytes = run.buffers.at(name);
      const uint64_t hash = content_hash(
          std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
      fmt::print("  buffer {:<11} {} bytes, hash {:016x}\n", name, bytes.size(), hash);
      target_json["buffers"][name] = fmt::format("{:016x}", hash);
    }
    json["targets"].push_back(target_json);
    runs.push_back(std::move(run));
  }

  for (const testbench::DumpSpec& dump : tb.dumps) {
    write_dump(tb, dump, runs.front().buffers.at(dump.buffer));
    fmt::print("wrote {} (buffer {}, {})\n", dump.file.string(), dump.buffer, runs.front().target);
  }
  bool identical = true;
  for (const testbench::ExpectedFile& expected : tb.expected) {
    const std::string text = read_text_file(expected.file);
    const std::vector<std::byte> want(reinterpret_cast<const std::byte*>(text.data()),
                                      reinterpret_cast<const std::byte*>(text.data()) + text.size());
    for (const TestbenchRun& run : runs) {
      const std::string difference = first_difference(tb, expected.buffer, want,
                                                      run.buffers.at(expected.buffer), "expected",
                                                      run.target);
      if (difference.empty()) continue;
      identical = false;
      fmt::print("differs from {}: {}\n", expected.file.filename().string(), difference);
    }
  }
  if (verify)
    for (size_t i = 1; i < runs.size(); ++i)
      for (const std::string& name : tb.compare) {
        const std::string difference =
            first_difference(tb, name, runs.front().buffers.at(name), runs[i].buffers.at(name),
                             runs.front().target, runs[i].target);
        if (difference.empty()) continue;
        identical = false;
        fmt::print("difference: {}\n", difference);
      }
  json["identical"] = identical;
  if (!command.json.empty()) {
    std::ofstream(command.json) << json.dump(2) << "\n";
    fmt::print("wrote {}\n", command.json.string());
  }
  if (verify || !tb.expected.empty())
    fmt::print("{}\n", identical ? fmt::format("verdict: {} bit-identical{}",
                                               fmt::join(command.targets, ", "),
                                               tb.expected.empty() ? "" : " and as expected")
                                 : std::string("verdict: DIFFERENCES (see above)"));
  if (!identical) exit_with(TestbenchStatus::different);
}

}  // namespace threefold::cli
