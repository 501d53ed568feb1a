// Feeds arbitrary bytes to one binary reader, with and without --skip-bad. Any crash, leak,
// sanitizer report or exception other than StreamError is a bug.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/open_reader.hpp"

#define STRINGIFY2(x) #x
#define STRINGIFY(x) STRINGIFY2(x)

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace threefold;
  const auto format = parse_stream_format(STRINGIFY(FUZZ_FORMAT));
  for (bool skip_bad : {false, true}) {
    ReadOptions options;
    options.skip_bad = skip_bad;
    try {
      auto reader =
          open_reader(ByteSource(std::vector<uint8_t>(data, data + size), "fuzz"), options, format);
      EventChunk chunk;
      while (reader->read(chunk, 1000)) {
      }
    } catch (const StreamError&) {
    }
  }
  return 0;
}
