#pragma once
// Readers of Prophesee's binary formats. Construct through open_reader(); exposed for tests.
#include <memory>

#include "io/event_reader.hpp"
#include "io/percent_header.hpp"

namespace threefold {

std::unique_ptr<EventReader> make_dat_reader(ByteSource source, const PercentHeader& header,
                                             const ReadOptions& options);
std::unique_ptr<EventReader> make_evt2_reader(ByteSource source, const PercentHeader& header,
                                              const ReadOptions& options);
std::unique_ptr<EventReader> make_evt3_reader(ByteSource source, const PercentHeader& header,
                                              const ReadOptions& options);

}  // namespace threefold
