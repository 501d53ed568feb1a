// Unit testbenches of the RTL blocks in the style of MatchLib's verification matrix: random
// valid/ready stalls on the source and the sink (several seeds, each logged), a scoreboard
// against a C++ model of the block, and the FIFO's full and empty corners. THREEFOLD_RTL_FST=DIR
// writes an FST per test into DIR.
#include <gtest/gtest.h>
#include <verilated.h>
#include <verilated_fst_c.h>

#include <cstdlib>
#include <deque>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "Vchannel_fifo_d1.h"
#include "Vchannel_fifo_d4.h"
#include "Vlevel_producer_8x4.h"

namespace threefold::rtl {
namespace {

// Clocks a verilated module and, on request, traces it.
template <typename Dut>
class Bench {
 public:
  explicit Bench(const std::string& name) : context_(std::make_unique<VerilatedContext>()) {
    const char* dir = std::getenv("THREEFOLD_RTL_FST");
    if (dir) context_->traceEverOn(true);
    dut_ = std::make_unique<Dut>(context_.get());
    if (dir) {
      trace_ = std::make_unique<VerilatedFstC>();
      dut_->trace(trace_.get(), 99);
      trace_->open((std::string(dir) + "/" + name + ".fst").c_str());
    }
    dut_->clk = 0;
    dut_->reset = 1;
    tick();
    tick();
    dut_->reset = 0;
  }
  ~Bench() {
    if (trace_) trace_->close();
    dut_->final();
  }
  Dut& operator*() { return *dut_; }
  Dut* operator->() { return dut_.get(); }
  // Inputs set for this cycle are seen by its rising edge; call settle() before sampling.
  void settle() { dut_->eval(); }
  void tick() {
    dut_->clk = 0;
    dut_->eval();
    dump();
    dut_->clk = 1;
    dut_->eval();
    dump();
    ++cycle_;
  }
  uint64_t cycle() const { return cycle_; }

 private:
  void dump() {
    if (trace_) trace_->dump(context_->time());
    context_->timeInc(1);
  }
  std::unique_ptr<VerilatedContext> context_;
  std::unique_ptr<Dut> dut_;
  std::unique_ptr<VerilatedFstC> trace_;
  uint64_t cycle_ = 0;
};

struct StallCase {
  uint32_t seed;
  double stall;  // probability that the source withholds a value, and that the sink refuses one
};

std::string name_of(const testing::TestParamInfo<StallCase>& info) {
  return "seed" + std::to_string(info.param.seed) + "_stall" +
         std::to_string(int(info.param.stall * 100));
}

const auto stall_matrix = testing::Values(
    StallCase{1, 0.3}, StallCase{2, 0.3}, StallCase{3, 0.3}, StallCase{4, 0.3}, StallCase{5, 0.3},
    StallCase{1, 0.7}, StallCase{2, 0.7}, StallCase{3, 0.7}, StallCase{4, 0.7}, StallCase{5, 0.7});

// The FIFO against a std::deque: every cycle, ready, valid and fill agree with the model, and
// the words come out in order.
template <typename Fifo>
void random_stalls(const StallCase& c, int depth, const std::string& name) {
  testing::Test::RecordProperty("seed", int(c.seed));
  std::printf("[ seed     ] %u, stall %.0f%%, depth %d\n", c.seed, c.stall * 100, depth);
  Bench<Fifo> bench(name);
  std::mt19937 rng(c.seed);
  std::bernoulli_distribution stall(c.stall);
  std::deque<uint32_t> model;
  constexpr int words = 2000;
  uint32_t next = c.seed * 100000u;
  int sent = 0, received = 0;
  uint64_t full_cycles = 0, empty_cycles = 0;
  while (received < words) {
    ASSERT_LT(bench.cycle(), 100000u) << "no progress";
    bench->in_valid = sent < words && !stall(rng);
    bench->in_data = next;
    bench->out_ready = !stall(rng);
    bench.settle();
    ASSERT_EQ(bench->in_ready, model.size() < size_t(depth)) << "cycle " << bench.cycle();
    ASSERT_EQ(bench->out_valid, !model.empty()) << "cycle " << bench.cycle();
    ASSERT_EQ(bench->fill, model.size()) << "cycle " << bench.cycle();
    full_cycles += model.size() == size_t(depth);
    empty_cycles += model.empty();
    const bool took = bench->in_valid && bench->in_ready;
    if (bench->out_valid && bench->out_ready) {
      ASSERT_EQ(bench->out_data, model.front()) << "word " << received;
      model.pop_front();
      ++received;
    }
    if (took) {
      model.push_back(next++);
      ++sent;
    }
    bench.tick();
  }
  EXPECT_GT(full_cycles, 0u) << "the FIFO was never full: the stalls did not reach the corner";
  EXPECT_GT(empty_cycles, 0u);
}

class FifoStalls : public testing::TestWithParam<StallCase> {};

TEST_P(FifoStalls, Depth4MatchesTheScoreboard) {
  random_stalls<Vchannel_fifo_d4>(GetParam(), 4, "fifo_d4_" + name_of({GetParam(), 0}));
}

TEST_P(FifoStalls, Depth1MatchesTheScoreboard) {
  random_stalls<Vchannel_fifo_d1>(GetParam(), 1, "fifo_d1_" + name_of({GetParam(), 0}));
}

INSTANTIATE_TEST_SUITE_P(Matrix, FifoStalls, stall_matrix, name_of);

TEST(FifoCorners, FullRefusesAWriteEvenWhileReadingAndEmptyOffersNothing) {
  Bench<Vchannel_fifo_d4> bench("fifo_corners");
  bench->out_ready = 0;
  bench.settle();
  EXPECT_FALSE(bench->out_valid) << "empty after reset";
  EXPECT_TRUE(bench->in_ready);
  for (uint32_t v = 0; v < 4; ++v) {
    bench->in_valid = 1;
    bench->in_data = 10 + v;
    bench.tick();
  }
  bench.settle();
  EXPECT_EQ(bench->fill, 4u);
  EXPECT_FALSE(bench->in_ready) << "full";
  // Full, reading and offering in one cycle: the read happens, the write does not.
  bench->in_data = 99;
  bench->out_ready = 1;
  bench.settle();
  EXPECT_EQ(bench->out_data, 10u);
  bench.tick();
  bench.settle();
  EXPECT_EQ(bench->fill, 3u);
  bench->in_valid = 0;
  for (uint32_t v = 11; v < 14; ++v) {
    bench.settle();
    ASSERT_TRUE(bench->out_valid);
    EXPECT_EQ(bench->out_data, v);
    bench.tick();
  }
  bench.settle();
  EXPECT_FALSE(bench->out_valid) << "empty again: 99 was never written";
  EXPECT_EQ(bench->fill, 0u);
  // A word written at an edge can be read in the next cycle, not the same one.
  bench->in_valid = 1;
  bench->in_data = 7;
  bench.settle();
  EXPECT_FALSE(bench->out_valid);
  bench.tick();
  bench->in_valid = 0;
  bench.settle();
  EXPECT_TRUE(bench->out_valid);
  EXPECT_EQ(bench->out_data, 7u);
}

// The level producer against the kernel's arithmetic: levels per pixel and camera, addresses
// drawn from a few pixels so that back-to-back packets hit the pixel just written (forwarding).
class LevelProducerStalls : public testing::TestWithParam<StallCase> {};

TEST_P(LevelProducerStalls, LevelsMatchTheScoreboardAtII1) {
  const StallCase c = GetParam();
  testing::Test::RecordProperty("seed", int(c.seed));
  std::printf("[ seed     ] %u, stall %.0f%%\n", c.seed, c.stall * 100);
  constexpr int width = 8, height = 4, cameras = 2;
  Bench<Vlevel_producer_8x4> bench("level_producer_" + name_of({c, 0}));
  bench->issue_interval = 1;
  bench->clear = 1;
  bench.tick();
  bench->clear = 0;
  uint64_t clear_cycles = 0;
  for (bench.settle(); bench->clearing; bench.settle(), ++clear_cycles) bench.tick();
  EXPECT_EQ(clear_cycles, uint64_t(width * height * cameras));

  std::mt19937 rng(c.seed);
  std::bernoulli_distribution stall(c.stall);
  std::uniform_int_distribution<int> pixel(0, 2), value(-3, 3), camera(0, 1);
  std::vector<int32_t> levels(width * height * cameras, 0);
  struct Packet {
    int32_t t, xy, value, camera;
  };
  std::deque<Packet> expected;  // what must come out, in order
  constexpr int packets = 3000;
  int sent = 0, received = 0;
  Packet offer{};
  bool offering = false;
  while (received < packets) {
    ASSERT_LT(bench.cycle(), 200000u) << "no progress";
    if (!offering && sent < packets && !stall(rng)) {
      const bool end = sent + 1 == packets;
      const int x = pixel(rng), y = pixel(rng), cam = camera(rng);
      offer = {end ? -1 : sent, x | (y << 16), value(rng), cam};
      offering = true;
    }
    bench->in_valid = offering;
    bench->in_t = uint32_t(offer.t);
    bench->in_xy = uint32_t(offer.xy);
    bench->in_value = uint32_t(offer.value);
    bench->in_camera = uint32_t(offer.camera);
    bench->out_ready = !stall(rng);
    bench.settle();
    if (bench->out_valid && bench->out_ready) {
      ASSERT_FALSE(expected.empty());
      const Packet e = expected.front();
      expected.pop_front();
      EXPECT_EQ(int32_t(bench->out_t), e.t) << "packet " << received;
      EXPECT_EQ(int32_t(bench->out_xy), e.xy);
      EXPECT_EQ(int32_t(bench->out_level), e.value) << "packet " << received;
      EXPECT_EQ(int32_t(bench->out_camera), e.camera);
      ++received;
    }
    if (offering && bench->in_ready) {
      Packet out = offer;
      if (offer.t != -1) {
        int32_t& level = levels[size_t(offer.camera * width * height + (offer.xy >> 16) * width +
                                       (offer.xy & 0xFFFF))];
        level += offer.value;
        out.value = level;
      } else {
        out.value = -1;
      }
      expected.push_back(out);
      offering = false;
      ++sent;
    }
    bench.tick();
  }
}

INSTANTIATE_TEST_SUITE_P(Matrix, LevelProducerStalls, stall_matrix, name_of);

TEST(LevelProducerTiming, BackToBackPacketsTakeOneCycleEachPlusTwoOfLatency) {
  for (int ii : {1, 4}) {
    Bench<Vlevel_producer_8x4> bench("level_producer_timing_ii" + std::to_string(ii));
    bench->issue_interval = uint32_t(ii);
    bench->out_ready = 1;
    constexpr int packets = 100;
    int sent = 0, received = 0;
    uint64_t first_in = 0, last_out = 0;
    while (received < packets) {
      ASSERT_LT(bench.cycle(), 10000u);
      bench->in_valid = sent < packets;
      bench->in_t = uint32_t(sent);
      bench->in_xy = uint32_t(sent % 8);
      bench->in_value = 1;
      bench->in_camera = 0;
      bench.settle();
      if (bench->out_valid) {
        ++received;
        last_out = bench.cycle();
      }
      if (bench->in_valid && bench->in_ready) {
        if (sent == 0) first_in = bench.cycle();
        ++sent;
      }
      bench.tick();
    }
    // Accepted in cycles first_in + k*II; each is at the output two cycles later.
    EXPECT_EQ(last_out - first_in, uint64_t((packets - 1) * ii + 2)) << "II " << ii;
  }
}

}  // namespace
}  // namespace threefold::rtl
