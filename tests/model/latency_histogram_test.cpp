// The cycle model's latencies in bounded memory: exact below 2048 cycles, within one part in
// 1024 above, against the exact order statistics of the same values.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "cycle/latency_histogram.hpp"

namespace threefold::model {
namespace {

uint64_t exact_quantile(std::vector<uint64_t> values, double q) {
  std::sort(values.begin(), values.end());
  return values[size_t(q * double(values.size() - 1))];
}

TEST(LatencyHistogram, ExactBelow2048Cycles) {
  LatencyHistogram h;
  std::vector<uint64_t> values;
  std::mt19937_64 random(7);
  for (int i = 0; i < 5000; ++i) {
    values.push_back(random() % 2048);
    h.add(values.back());
  }
  for (double q : {0.0, 0.01, 0.5, 0.99, 1.0})
    EXPECT_EQ(h.quantile_cycles(q), exact_quantile(values, q)) << q;
  EXPECT_EQ(h.max_cycles(), *std::max_element(values.begin(), values.end()));
  EXPECT_EQ(h.count(), values.size());
}

TEST(LatencyHistogram, WithinOnePartIn1024Above) {
  LatencyHistogram h;
  std::vector<uint64_t> values;
  std::mt19937_64 random(11);
  for (int i = 0; i < 20000; ++i) {
    values.push_back(random() % (uint64_t(1) << (11 + i % 30)));
    h.add(values.back());
  }
  for (double q : {0.1, 0.5, 0.9, 0.99}) {
    const uint64_t want = exact_quantile(values, q);
    const uint64_t got = h.quantile_cycles(q);
    EXPECT_LE(got, want) << q;  // a bucket's lowest value
    EXPECT_GE(double(got), double(want) * (1 - 1.0 / 1024)) << q;
  }
  EXPECT_EQ(h.max_cycles(), *std::max_element(values.begin(), values.end()));
}

TEST(LatencyHistogram, BucketEdges) {
  for (uint64_t v : {2047ull, 2048ull, 2049ull, 4095ull, 4096ull, (1ull << 40) + 12345}) {
    LatencyHistogram h;
    h.add(v);
    const uint64_t got = h.quantile_cycles(0.5);
    EXPECT_LE(got, v);
    EXPECT_GE(double(got), double(v) * (1 - 1.0 / 1024)) << v;
  }
  LatencyHistogram h;
  h.add(2048);
  EXPECT_EQ(h.quantile_cycles(0.5), 2048u);  // powers of two are their bucket's lowest value
}

}  // namespace
}  // namespace threefold::model
