// The estimator's logic on small kernels, with the unit cost model (every operation one cycle and
// one ALM per bit, divide 10, fadd 4), so that these tests check the estimator, not the table.
#include <gtest/gtest.h>

#include <algorithm>

#include "designs/design_config.hpp"
#include "estimator/design_estimate.hpp"
#include "support/test_files.hpp"

namespace threefold::model {
namespace {

std::filesystem::path kernel(const std::string& name) {
  return test::source_dir() / "tests" / "data" / "kernels" / name;
}

const LoopEstimate& only_loop(const DesignEstimate& d) {
  EXPECT_EQ(d.kernels.size(), 1u);
  EXPECT_EQ(d.kernels.at(0).loops.size(), 1u);
  return d.kernels.at(0).loops.at(0);
}

TEST(Estimator, FloatingPointAccumulationHasTheAddersLatencyAsII) {
  const auto d = estimate_source(kernel("fp_accumulate.cl"), "fp", {}, "unit");
  const LoopEstimate& loop = only_loop(d);
  EXPECT_EQ(loop.ii, 4) << loop.ii_reason;  // the unit model's fadd latency
  EXPECT_NE(loop.ii_reason.find("register"), std::string::npos) << loop.ii_reason;
  EXPECT_FALSE(loop.trip_count.has_value()) << "n is data-dependent";
}

TEST(Estimator, ArrayReadThreeTimesIsReplicatedThreeTimesOrDoublePumpedOnce) {
  const auto d = estimate_source(kernel("three_reads.cl"), "three", {}, "unit");
  ASSERT_EQ(d.kernels.size(), 1u);
  ASSERT_EQ(d.kernels[0].memories.size(), 1u);
  const MemoryEstimate& m = d.kernels[0].memories[0];
  EXPECT_EQ(m.name, "table");
  EXPECT_EQ(m.reads_per_bank, 3);
  EXPECT_EQ(m.writes_per_bank, 1);
  EXPECT_EQ(m.single_pumped_replicates, 3);
  EXPECT_EQ(m.double_pumped_replicates, 1);
  EXPECT_TRUE(m.double_pumped) << "one double-pumped replicate is the cheaper choice";
  EXPECT_EQ(m.replicates, 1);
}

TEST(Estimator, IntegerDivideCostsFarMoreThanAnAdd) {
  const auto add = estimate_source(kernel("arithmetic.cl"), "add", {}, "unit");
  const auto divide =
      estimate_source(kernel("arithmetic.cl"), "divide", {{"USE_DIVIDE", "1"}}, "unit");
  const double add_alms = add.kernels.at(0).by_source.at("operators").alms;
  const double divide_alms = divide.kernels.at(0).by_source.at("operators").alms;
  // The kernels differ in one 32-bit operation: unit costs 10 ALMs per bit for a divide, 1 for an
  // add.
  EXPECT_GE(divide_alms - add_alms, 5 * 32) << add_alms << " vs " << divide_alms;
  EXPECT_GT(only_loop(divide).latency_cycles, only_loop(add).latency_cycles + 5);
}

// The deadline scan of the `simple` design at a small size: unroll factors 4, 2 and 1 over a
// 4-pixel row.
TEST(Estimator, HalvingTheUnrollFactorHalvesTheScanAndDoublesItsTrips) {
  auto scan = [](int unroll) {
    KernelConfig config;
    config.params.width = 16;
    config.params.height = 4;
    config.scan_unroll = unroll;
    return estimate_design("simple", config.defines(), "unit");
  };
  auto check_loop_trips = [](const DesignEstimate& d) {
    std::vector<uint64_t> trips;
    for (const auto& l : d.kernels.at(0).loops)
      if (l.depth == 3 && l.trip_count && !l.conditional) trips.push_back(*l.trip_count);
    return trips;
  };
  const auto u8 = scan(8), u4 = scan(4), u2 = scan(2);
  const auto t8 = check_loop_trips(u8), t4 = check_loop_trips(u4), t2 = check_loop_trips(u2);
  ASSERT_FALSE(t8.empty());
  ASSERT_FALSE(t4.empty());
  ASSERT_FALSE(t2.empty());
  EXPECT_EQ(t8.front(), 2u);  // 16 pixels in steps of 8
  EXPECT_EQ(t4.front(), 4u);  // twice the trips at half the unroll
  EXPECT_EQ(t2.front(), 8u);
  const auto alms = [](const DesignEstimate& d) {
    return d.kernels[0].by_source.at("operators").alms;
  };
  EXPECT_LT(alms(u4), alms(u8));
  EXPECT_LT(alms(u2), alms(u4));
  EXPECT_TRUE(check_loop_trips(scan(16)).empty()) << "a fully unrolled scan is no loop at all";
}

TEST(Estimator, ChannelsHaveOneWriterAndOneReader) {
  KernelConfig config;
  config.params.width = 16;
  config.params.height = 4;
  const auto d = estimate_design("channels", config.defines(), "unit");
  ASSERT_EQ(d.channels.size(), 1u);
  EXPECT_EQ(d.channels[0].name, "ca2p");
  EXPECT_EQ(d.channels[0].depth, CA2P_DEPTH);
  EXPECT_EQ(d.channels[0].width_bits, 128);
  EXPECT_EQ(d.channels[0].writers, std::vector<std::string>{"combinedAggregator"});
  EXPECT_EQ(d.channels[0].readers, std::vector<std::string>{"combinedPixelProducer"});
}

TEST(Estimator, BankingFollowsTheUnrolledWalk) {
  KernelConfig config;
  config.params.width = 16;
  config.params.height = 4;
  const auto d = estimate_design("combined", config.defines(), "unit");
  const auto& memories = d.kernels.at(0).memories;
  const auto rtime = std::find_if(memories.begin(), memories.end(),
                                  [](const auto& m) { return m.name == "rtime"; });
  ASSERT_NE(rtime, memories.end());
  EXPECT_EQ(rtime->banks, 16) << "one bank per unrolled pixel of a row";
  EXPECT_EQ(rtime->replicates, 1);
}

}  // namespace
}  // namespace threefold::model
