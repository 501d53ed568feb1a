#include "cycle/latency_histogram.hpp"

#include <bit>
#include <stdexcept>

namespace threefold::model {
namespace {

constexpr unsigned mantissa_bits = 11;
constexpr uint64_t exact_below = uint64_t(1) << mantissa_bits;  // 2048
constexpr uint64_t half = exact_below / 2;                      // buckets per power of two

size_t bucket_of(uint64_t v) {
  if (v < exact_below) return size_t(v);
  const unsigned shift = unsigned(std::bit_width(v)) - mantissa_bits;
  return size_t(exact_below + (shift - 1) * half + ((v >> shift) - half));
}

uint64_t lowest_value(size_t bucket) {
  if (bucket < exact_below) return bucket;
  const uint64_t above = bucket - exact_below;
  const unsigned shift = unsigned(above / half) + 1;
  return (above % half + half) << shift;
}

}  // namespace

void LatencyHistogram::add(uint64_t latency_cycles) {
  const size_t b = bucket_of(latency_cycles);
  if (b >= buckets_.size()) buckets_.resize(b + 1, 0);
  ++buckets_[b];
  ++count_;
  if (latency_cycles > max_cycles_) max_cycles_ = latency_cycles;
}

uint64_t LatencyHistogram::quantile_cycles(double q) const {
  if (count_ == 0) throw std::logic_error("quantile of no latencies");
  const auto rank = uint64_t(q * double(count_ - 1));
  uint64_t below = 0;
  for (size_t b = 0; b < buckets_.size(); ++b) {
    below += buckets_[b];
    if (below > rank) return lowest_value(b);
  }
  return max_cycles_;
}

}  // namespace threefold::model
