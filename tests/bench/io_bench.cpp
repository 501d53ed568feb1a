// Decode throughput of the binary readers on one core, from memory so the disk is not measured.
// DAT uses synthetic records; EVT 2.0 and 3.0 use the real recordings of ../shared/streams.
#include <benchmark/benchmark.h>

#include <fstream>
#include <iterator>
#include <random>

#include "io/open_reader.hpp"

namespace threefold {
namespace {

std::vector<uint8_t> load(const std::string& name) {
  std::ifstream in(std::string(THREEFOLD_STREAMS_DIR) + "/" + name, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<uint8_t> synthetic_dat(size_t events) {
  std::vector<uint8_t> bytes;
  const std::string header =
      "% Data file containing CD events.\n% Version 2\n% Width 1280\n% Height 720\n";
  bytes.insert(bytes.end(), header.begin(), header.end());
  bytes.push_back(0x00);
  bytes.push_back(0x08);
  std::minstd_rand rng(1);
  uint32_t t = 0;
  for (size_t i = 0; i < events; ++i) {
    t += static_cast<uint32_t>(rng() % 2);
    const auto data =
        static_cast<uint32_t>((rng() % 1280) | (rng() % 720) << 14 | (rng() % 2) << 28);
    for (uint32_t word : {t, data})
      for (int b = 0; b < 4; ++b) bytes.push_back(static_cast<uint8_t>(word >> (8 * b)));
  }
  return bytes;
}

void decode(benchmark::State& state, const std::vector<uint8_t>& bytes) {
  if (bytes.empty()) {
    state.SkipWithError("recording missing");
    return;
  }
  uint64_t events = 0;
  EventChunk chunk;
  for (auto _ : state) {
    state.PauseTiming();
    ByteSource source(bytes, "memory");
    state.ResumeTiming();
    auto reader = open_reader(std::move(source));
    while (reader->read(chunk)) events += chunk.events.size();
    benchmark::DoNotOptimize(chunk.events.data());
  }
  state.counters["events_per_s"] =
      benchmark::Counter(static_cast<double>(events), benchmark::Counter::kIsRate);
}

void BM_DecodeDat(benchmark::State& state) {
  static const auto bytes = synthetic_dat(4'000'000);
  decode(state, bytes);
}
void BM_DecodeEvt2(benchmark::State& state) {
  static const auto bytes = load("gen3_640x480.evt2.raw");
  decode(state, bytes);
}
void BM_DecodeEvt3(benchmark::State& state) {
  static const auto bytes = load("gen41_1280x720.evt3.raw");
  decode(state, bytes);
}

BENCHMARK(BM_DecodeDat)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DecodeEvt2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DecodeEvt3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace threefold

BENCHMARK_MAIN();
