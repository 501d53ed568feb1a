#pragma once
#include <memory>

#include "io/event_reader.hpp"
#include "io/percent_header.hpp"

namespace threefold {

// Text rows `t x y p [camera [ground_truth]]`, or CSV rows `x,y,p,t` as Metavision writes them.
std::unique_ptr<EventReader> make_text_reader(ByteSource source, const PercentHeader& header,
                                              StreamFormat format, const ReadOptions& options);

}  // namespace threefold
