// The cycle model's timing of users' kernels, where the arithmetic predicts it exactly
// (README, "Users' kernels on every build"): a `#pragma ii 2` loop takes 2 cycles per iteration;
// an NDRange kernel's work-items enter its pipeline one per cycle and its latency is paid once
// per barrier per work-group and once at the end, and num_simd_work_items(N) issues N a cycle;
// the host's wait between two launches puts the
// second after the first.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "cycle/timing_table.hpp"
#include "file/testbench_file.hpp"
#include "frontend/sdk_frontend.hpp"
#include "model_cycle/sdk_model_backend.hpp"
#include "native/sdk_native_build.hpp"
#include "runner/testbench_run.hpp"
#include "support/test_files.hpp"

namespace threefold {
namespace {

uint64_t model_cycles(const std::string& yaml) {
  const auto file = test::write_file("tb.yaml", yaml);
  testbench::Testbench tb = testbench::read_testbench(file);
  const model::SdkModule parsed = model::compile_sdk_source(tb.source());
  testbench::check_against_program(tb, parsed.program);
  auto backend = make_sdk_model_backend(tb.source(), {});
  return testbench::run_testbench(tb, parsed.program, *backend, "model").result.cycles;
}

std::string kernel(const std::string& name) {
  return (test::source_dir() / "tests" / "kernels" / "sdk" / name).string();
}

std::string ii_two(int n) {
  return fmt::format(R"(kernel: {}
buffers:
  input: {{type: int, count: {}, fill: ramp}}
  out:   {{type: int, count: {}}}
launches:
  - {{kernel: scale, args: {{in: input, out: out, n: {}}}}}
)",
                     kernel("ii_two.cl"), n, n, n);
}

std::string local_barrier(int global, int local) {
  return fmt::format(R"(kernel: {}
buffers:
  input: {{type: int, count: {}, fill: ramp}}
  out:   {{type: int, count: {}}}
launches:
  - {{kernel: reverse_groups, args: {{in: input, out: out}}, global: [{}], local: [{}]}}
)",
                     kernel("local_barrier.cl"), global, global, global, local);
}

TEST(SdkModelTiming, IiTwoLoopTakesTwoCyclesPerIteration) {
  const uint64_t at_100 = model_cycles(ii_two(100));
  const uint64_t at_200 = model_cycles(ii_two(200));
  const uint64_t at_300 = model_cycles(ii_two(300));
  EXPECT_EQ(at_200 - at_100, 200u);
  EXPECT_EQ(at_300 - at_200, 200u);
}

TEST(SdkModelTiming, NdRangeIssuesOneWorkItemPerCycleAndDrainsAtEachBarrier) {
  const auto native =
      model::build_sdk_native({kernel("local_barrier.cl"), {}, {}, {}}, model::SdkBuild::timed);
  const int latency = model::read_timing_table(*native.object)
                          .kernel("reverse_groups")
                          .straight_line_latency_cycles;
  ASSERT_GT(latency, 0);
  // global work-items + (work-groups + 1) pipeline drains: one per group at its barrier, one at
  // the end of the range.
  for (const auto& [global, local] : {std::pair{64, 64}, {128, 64}, {256, 64}, {128, 16}})
    EXPECT_EQ(model_cycles(local_barrier(global, local)),
              uint64_t(global + (global / local + 1) * latency))
        << global << "/" << local;
}

std::string simd_scale(int global) {
  return fmt::format(R"(kernel: {}
buffers:
  input: {{type: int, count: {}, fill: ramp}}
  out:   {{type: int, count: {}}}
launches:
  - {{kernel: simd_scale, args: {{in: input, out: out, k: 3}}, global: [{}], local: [32]}}
)",
                     kernel("simd_scale.cl"), global, global, global);
}

TEST(SdkModelTiming, SimdKernelIssuesFourWorkItemsPerCycle) {
  const auto native =
      model::build_sdk_native({kernel("simd_scale.cl"), {}, {}, {}}, model::SdkBuild::timed);
  const int latency =
      model::read_timing_table(*native.object).kernel("simd_scale").straight_line_latency_cycles;
  ASSERT_GT(latency, 0);
  // num_simd_work_items(4): a quarter of the work-items' cycles, and one drain at the end (no
  // barrier).
  for (const int global : {128, 256, 1024})
    EXPECT_EQ(model_cycles(simd_scale(global)), uint64_t(global / 4 + latency)) << global;
}

std::string reverse_on_units(int global) {
  return fmt::format(R"(kernel: {}
buffers:
  input: {{type: int, count: {}, fill: ramp}}
  out:   {{type: int, count: {}}}
launches:
  - {{kernel: reverse_on_units, args: {{in: input, out: out, scratch: {{local: 64}}}}, global: [{}], local: [16]}}
)",
                     kernel("ndrange_compute_units.cl"), global, global, global);
}

TEST(SdkModelTiming, NdRangeComputeUnitsShareTheWorkGroups) {
  const auto native = model::build_sdk_native({kernel("ndrange_compute_units.cl"), {}, {}, {}},
                                              model::SdkBuild::timed);
  const int latency = model::read_timing_table(*native.object)
                          .kernel("reverse_on_units.cu0")
                          .straight_line_latency_cycles;
  ASSERT_GT(latency, 0);
  // Four units side by side, each issuing a quarter of the work-items and draining once per
  // group at its barrier and once at the end.
  for (const int global : {128, 256, 512})
    EXPECT_EQ(model_cycles(reverse_on_units(global)),
              uint64_t(global / 4 + (global / 16 / 4 + 1) * latency))
        << global;
}

// The two kernels of wait_between_launches.cl on two queues, with or without the host's wait
// between them, or one of them alone.
std::string two_launches(const std::string& launches) {
  return fmt::format(R"(kernel: {}
buffers:
  data: {{type: int, count: 256}}
  out:  {{type: int, count: 1}}
launches:
{})",
                     kernel("wait_between_launches.cl"), launches);
}

TEST(SdkModelTiming, WaitBetweenLaunchesRunsThemOneAfterTheOther) {
  const std::string fill = "  - {kernel: fill, args: {data: data, n: 256}, queue: 0";
  const std::string total = "  - {kernel: total, args: {data: data, n: 256, out: out}, queue: 1}\n";
  const uint64_t fill_alone = model_cycles(two_launches(fill + "}\n"));
  const uint64_t total_alone = model_cycles(two_launches(total));
  const uint64_t side_by_side = model_cycles(two_launches(fill + "}\n" + total));
  const uint64_t waited = model_cycles(two_launches(fill + ", wait: true}\n" + total));
  EXPECT_EQ(waited, fill_alone + total_alone);
  EXPECT_EQ(side_by_side, std::max(fill_alone, total_alone));
}

}  // namespace
}  // namespace threefold
