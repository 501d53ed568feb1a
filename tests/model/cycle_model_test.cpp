// The cycle model's runtime on small kernels: exact cycle counts, the stalls of a slow consumer,
// deadlock reports naming kernel, channel, operation and line, the static channel check, data
// left in channels, and the depth search.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <systemc>

#include "cycle/cycle_sim.hpp"
#include "cycle/depth_search.hpp"
#include "cycle/timing_table.hpp"
#include "native/native_module.hpp"
#include "support/test_files.hpp"

namespace threefold::model {
namespace {

constexpr double clock_mhz = 250;  // 4000 ps per cycle: every figure below is in cycles

std::filesystem::path kernel(const std::string& name) {
  return test::source_dir() / "tests" / "data" / "kernels" / "cycle" / name;
}

std::shared_ptr<NativeModule> timed(const std::string& name,
                                    const std::map<std::string, std::string>& defines = {}) {
  return load_kernel_module(kernel(name), defines, NativeBuild::timed);
}

// "file.cl:N" of the first line of `name` containing `text`.
std::string line_of(const std::string& name, const std::string& text) {
  std::ifstream in(kernel(name));
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(text) != std::string::npos) return name + ":" + std::to_string(n);
  ADD_FAILURE() << text << " not in " << name;
  return "";
}

CycleSimOptions options(std::map<std::string, int> depths = {}) {
  CycleSimOptions o;
  o.clock_mhz = clock_mhz;
  o.depth_overrides = std::move(depths);
  return o;
}

const KernelStats& stats_of(const std::vector<KernelStats>& all, const std::string& name) {
  for (const KernelStats& k : all)
    if (k.name == name) return k;
  throw std::runtime_error("no kernel " + name);
}

class CountedLoop : public testing::TestWithParam<int> {};

TEST_P(CountedLoop, TakesNTimesIIPlusLatencyPlusTheStraightLineLatency) {
  const int n = GetParam();
  const auto module = timed("counted_loop.cl");
  const KernelTiming timing = read_timing_table(*module).kernel("countedLoop");
  ASSERT_EQ(timing.loops.size(), 1u);
  ASSERT_EQ(timing.loops[0].ii, 1);
  const int latency = timing.loops[0].latency_cycles;
  const int straight_line = timing.straight_line_latency_cycles;
  EXPECT_GT(latency, 1) << "a global store alone takes several cycles";

  CycleSim sim(options());
  sim.attach(module);
  std::vector<int> out(size_t(std::max(n, 1)));
  uint64_t end_cycle = 0;
  sim.run([&] {
    sim.launch(
        "countedLoop", [&] { module->function<void(int*, int)>("countedLoop")(out.data(), n); }, 0);
    sim.wait_kernels();
    end_cycle = sim.now_cycles();
  });
  // A loop that is not entered (n = 0) adds nothing, not even its latency.
  const uint64_t expected =
      uint64_t(straight_line) + (n > 0 ? uint64_t(n) * 1 + uint64_t(latency) : 0);
  std::printf("[ figures  ] n %d, II 1, loop latency %d, straight-line latency %d: %llu cycles\n",
              n, latency, straight_line, static_cast<unsigned long long>(end_cycle));
  EXPECT_EQ(end_cycle, expected);
  EXPECT_EQ(stats_of(sim.kernel_stats(), "countedLoop").busy_cycles, expected);
  EXPECT_EQ(stats_of(sim.kernel_stats(), "countedLoop").stalled_cycles(), 0u);
  if (n > 0) {
    EXPECT_EQ(out[size_t(n) - 1], n - 1 + 7);
  }
}

INSTANTIATE_TEST_SUITE_P(Iterations, CountedLoop, testing::Values(0, 1, 1000));

// producer_consumer.cl's two kernels passing n values, launched together.
void run_producer_consumer(CycleSim& sim, const NativeModule& module, int n) {
  int result = 0;
  sim.run([&] {
    sim.launch(
        "producer", [&] { module.function<void(int)>("producer")(n); }, 0);
    sim.launch(
        "consumer", [&] { module.function<void(int*, int)>("consumer")(&result, n); }, 0);
    sim.wait_kernels();
  });
}

TEST(ProducerConsumer, SlowConsumerStallsTheProducerAsTheArithmeticPredicts) {
  constexpr int n = 200, depth = 4;
  const auto module = timed("producer_consumer.cl");
  const TimingTable table = read_timing_table(*module);
  ASSERT_EQ(table.kernel("producer").loops.at(0).ii, 1);
  const int ii_c = table.kernel("consumer").loops.at(0).ii;
  ASSERT_GT(ii_c, 1);  // the multiply's cycles
  const uint64_t sp = uint64_t(table.kernel("producer").straight_line_latency_cycles);
  const uint64_t sc = uint64_t(table.kernel("consumer").straight_line_latency_cycles);

  // The runtime's rules as a recurrence: write i completes at w[i] = max(w[i-1] + II_p,
  // r[i - depth]) (a slot frees when item i - depth is read); read i at r[i] = max(r[i-1] + II_c,
  // w[i] + 1) (one cycle through the FIFO).
  std::vector<uint64_t> w(n), r(n);
  uint64_t producer_stall = 0, consumer_stall = 0;
  for (int i = 0; i < n; ++i) {
    const uint64_t w_free = i == 0 ? sp : w[size_t(i) - 1] + 1;
    w[size_t(i)] = i >= depth ? std::max(w_free, r[size_t(i - depth)]) : w_free;
    producer_stall += w[size_t(i)] - w_free;
    const uint64_t r_free = i == 0 ? sc : r[size_t(i) - 1] + uint64_t(ii_c);
    r[size_t(i)] = std::max(r_free, w[size_t(i)] + 1);
    consumer_stall += r[size_t(i)] - r_free;
  }
  // Closed form of the steady state: after the FIFO fills, the producer waits II_c - 1 cycles
  // per item.
  EXPECT_GE(producer_stall, uint64_t(ii_c - 1) * uint64_t(n - depth - 2));
  EXPECT_LE(producer_stall, uint64_t(ii_c - 1) * uint64_t(n - depth + 2));

  CycleSim sim(options());
  sim.attach(module);
  run_producer_consumer(sim, *module, n);
  const auto stats = sim.kernel_stats();
  std::printf(
      "[ figures  ] n %d, depth %d: producer stalled %llu cycles, consumer %llu (predicted "
      "%llu, %llu)\n",
      n, depth, static_cast<unsigned long long>(stats_of(stats, "producer").stalled_cycles()),
      static_cast<unsigned long long>(stats_of(stats, "consumer").stalled_cycles()),
      static_cast<unsigned long long>(producer_stall),
      static_cast<unsigned long long>(consumer_stall));
  EXPECT_EQ(stats_of(stats, "producer").stalled_cycles(), producer_stall);
  EXPECT_EQ(stats_of(stats, "consumer").stalled_cycles(), consumer_stall);
  const auto channels = sim.channel_stats();
  ASSERT_EQ(channels.size(), 1u);
  EXPECT_EQ(channels[0].name, "link");
  EXPECT_EQ(channels[0].max_fill, depth);
  EXPECT_EQ(channels[0].writes, uint64_t(n));
  EXPECT_TRUE(sim.leftover_warnings().empty());
}

// The activity timeline holds every busy and stalled cycle the kernel statistics count, in bins
// no later than the run's end.
TEST(ProducerConsumer, TheActivityTimelineAccountsForEveryBusyAndStalledCycle) {
  constexpr int n = 200;
  const auto module = timed("producer_consumer.cl");
  CycleSim sim(options());
  sim.attach(module);
  sim.record_activity(0.01);  // a few cycles per bin: many bins, each split exactly
  run_producer_consumer(sim, *module, n);
  for (const KernelStats& k : sim.kernel_stats()) {
    ASSERT_GT(k.activity_bin_cycles, 0u) << k.name;
    uint64_t busy = 0, stalled = 0;
    for (const auto& [b, s] : k.activity) {
      EXPECT_LE(b + s, k.activity_bin_cycles) << k.name;
      busy += b;
      stalled += s;
    }
    EXPECT_EQ(busy, k.busy_cycles) << k.name;
    EXPECT_EQ(stalled, k.stalled_cycles()) << k.name;
    EXPECT_LE(k.activity.size() * k.activity_bin_cycles,
              sim.cycles_since_start() + k.activity_bin_cycles)
        << k.name;
  }
}

TEST(ProducerConsumer, ValuesLeftInAChannelAreReported) {
  const auto module = timed("producer_consumer.cl", {{"LINK_DEPTH", "8"}});
  CycleSim sim(options());
  sim.attach(module);
  int result = 0;
  sim.run([&] {
    sim.launch(
        "producer", [&] { module->function<void(int)>("producer")(10); }, 0);
    sim.launch(
        "consumer", [&] { module->function<void(int*, int)>("consumer")(&result, 7); }, 0);
    sim.wait_kernels();
  });
  const auto warnings = sim.leftover_warnings();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("link: 3 values left"), std::string::npos) << warnings[0];
}

// Runs two kernels of `file` to a deadlock and returns what the model reported.
DeadlockError deadlock_of(const std::string& file, const std::function<void(NativeModule&)>& a,
                          const std::string& a_name, const std::function<void(NativeModule&)>& b,
                          const std::string& b_name) {
  const auto module = timed(file);
  CycleSim sim(options());
  sim.attach(module);
  try {
    sim.run([&] {
      sim.launch(
          a_name, [&] { a(*module); }, 0);
      sim.launch(
          b_name, [&] { b(*module); }, 0);
      sim.wait_kernels();
    });
  } catch (const DeadlockError& e) {
    std::printf("%s", e.what());  // the report as a user sees it
    return e;
  }
  ADD_FAILURE() << file << " did not deadlock";
  return DeadlockError("", {}, 0);
}

const BlockedCall& blocked(const DeadlockError& e, const std::string& waiter) {
  for (const BlockedCall& b : e.blocked())
    if (b.waiter == waiter) return b;
  throw std::runtime_error("no blocked call of " + waiter + " in:\n" + e.what());
}

TEST(Deadlock, ChannelsReadInTheOppositeOrderToTheWrites) {
  const auto e = deadlock_of(
      "wrong_read_order.cl", [](NativeModule& m) { m.function<void(int)>("writer")(5); }, "writer",
      [](NativeModule& m) {
        int out = 0;
        m.function<void(int*, int)>("reader")(&out, 5);
      },
      "reader");
  const BlockedCall& w = blocked(e, "writer");
  EXPECT_EQ(w.operation, "write");
  EXPECT_EQ(w.channel, "first");
  EXPECT_EQ(w.fill, 2);
  EXPECT_EQ(w.depth, 2);
  EXPECT_EQ(w.location, line_of("wrong_read_order.cl", "WRITE_CHANNEL(first"));
  EXPECT_EQ(w.waits_for, "reader");
  const BlockedCall& r = blocked(e, "reader");
  EXPECT_EQ(r.operation, "read");
  EXPECT_EQ(r.channel, "second");
  EXPECT_EQ(r.fill, 0);
  EXPECT_EQ(r.location, line_of("wrong_read_order.cl", "READ_CHANNEL(second"));
  const std::string report = e.what();
  EXPECT_NE(report.find("writer blocked on write of channel first (2/2) at wrong_read_order.cl:"),
            std::string::npos)
      << report;
  EXPECT_TRUE(report.find("wait-for cycle: writer -> reader -> writer") != std::string::npos ||
              report.find("wait-for cycle: reader -> writer -> reader") != std::string::npos)
      << report;
}

TEST(Deadlock, MissingEndPacketLeavesTheReaderWaitingForAFinishedWriter) {
  const auto e = deadlock_of(
      "missing_end_packet.cl", [](NativeModule& m) { m.function<void(int)>("writer")(3); },
      "writer",
      [](NativeModule& m) {
        int out = 0;
        m.function<void(int*)>("reader")(&out);
      },
      "reader");
  const BlockedCall& r = blocked(e, "reader");
  EXPECT_EQ(r.operation, "read");
  EXPECT_EQ(r.channel, "values");
  EXPECT_EQ(r.fill, 0);
  EXPECT_EQ(r.depth, 8);
  EXPECT_EQ(r.location, line_of("missing_end_packet.cl", "READ_CHANNEL(values"));
  EXPECT_EQ(r.waits_for, "writer");
  EXPECT_TRUE(r.waits_for_finished);
  EXPECT_NE(std::string(e.what()).find("end packet missing"), std::string::npos) << e.what();
}

TEST(Deadlock, CyclicDependencyBlocksBothReaders) {
  const auto e = deadlock_of(
      "cyclic_dependency.cl", [](NativeModule& m) { m.function<void(int)>("left")(4); }, "left",
      [](NativeModule& m) { m.function<void(int)>("right")(4); }, "right");
  EXPECT_EQ(blocked(e, "left").channel, "pong");
  EXPECT_EQ(blocked(e, "left").operation, "read");
  EXPECT_EQ(blocked(e, "left").location, line_of("cyclic_dependency.cl", "READ_CHANNEL(pong"));
  EXPECT_EQ(blocked(e, "right").channel, "ping");
  EXPECT_EQ(blocked(e, "right").location, line_of("cyclic_dependency.cl", "READ_CHANNEL(ping"));
  EXPECT_NE(std::string(e.what()).find("wait-for cycle"), std::string::npos) << e.what();
}

TEST(Deadlock, TheSimulationRunsAgainAfterADeadlock) {
  (void)deadlock_of(
      "cyclic_dependency.cl", [](NativeModule& m) { m.function<void(int)>("left")(4); }, "left",
      [](NativeModule& m) { m.function<void(int)>("right")(4); }, "right");
  const auto module = timed("counted_loop.cl");
  CycleSim sim(options());
  sim.attach(module);
  std::vector<int> out(10);
  sim.run([&] {
    sim.launch(
        "countedLoop", [&] { module->function<void(int*, int)>("countedLoop")(out.data(), 10); },
        0);
    sim.wait_kernels();
  });
  EXPECT_EQ(out[9], 16);
}

TEST(StaticCheck, TwoWriterKernelsOfOneChannelAreRefusedWithBothLines) {
  CycleSim sim(options());
  try {
    sim.attach(timed("two_writers.cl"));
    FAIL() << "attach accepted two writers";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("channel shared has 2 writer kernels"), std::string::npos) << message;
    EXPECT_NE(message.find("first at two_writers.cl:5"), std::string::npos) << message;
    EXPECT_NE(message.find("second at two_writers.cl:6"), std::string::npos) << message;
  }
}

// The burst pair: `data` must hold a whole burst (9 values).
std::optional<uint64_t> run_burst(const std::map<std::string, int>& depths) {
  const auto module = timed("burst.cl");
  CycleSim sim(options(depths));
  sim.attach(module);
  int out = 0;
  try {
    sim.run([&] {
      sim.launch(
          "writer", [&] { module->function<void(int)>("writer")(3); }, 0);
      sim.launch(
          "reader", [&] { module->function<void(int*, int)>("reader")(&out, 3); }, 0);
      sim.wait_kernels();
    });
  } catch (const DeadlockError&) {
    return std::nullopt;
  }
  EXPECT_EQ(out, 3 * (0 + 1 + 2 + 3 + 4 + 5 + 6 + 7 + 8));
  return sim.cycles_since_start();
}

TEST(DepthSearch, BurstDeadlocksAtEightAndCompletesAtNine) {
  EXPECT_FALSE(run_burst({{"data", 8}}).has_value());
  EXPECT_TRUE(run_burst({{"data", 9}}).has_value());
  const auto found = search_depths(run_burst, {{"data", 16}, {"control", 1}}, 64);
  ASSERT_EQ(found.size(), 2u);
  const ChannelDepths& data = found[1].channel == "data" ? found[1] : found[0];
  EXPECT_EQ(data.channel, "data");
  EXPECT_EQ(data.deadlock_free_depth, 9);
  ASSERT_TRUE(data.throughput_depth.has_value());
  EXPECT_GE(*data.throughput_depth, 9);
}

}  // namespace
}  // namespace threefold::model
