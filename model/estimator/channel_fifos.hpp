#pragma once
// Channels and host pipes as the estimator counts them: for each, its writer and reader kernels
// ("host" for the host's end of a host pipe), its width and declared depth from the IR, and the
// FIFO that implements it (registers, M20K, or the BSP's for a host pipe) with its cost. The
// static checks of the channel graph are channel_graph.hpp. Internal to the estimator.
#include <map>
#include <string>
#include <vector>

#include "estimator/analysis.hpp"
#include "estimator/estimate.hpp"

namespace llvm {
class Function;
}

namespace threefold::model::detail {

using ChannelMap = std::map<std::string, ChannelEstimate>;  // by channel name

// Adds kernel `f`'s channel reads and writes to `channels`.
void record_channel_ends(const llvm::Function& f, const Analysis& a, ChannelMap& channels);

// The FIFO of each channel, after every kernel is recorded; in name order.
std::vector<ChannelEstimate> implement_channels(const ChannelMap& channels, const Analysis& a);

}  // namespace threefold::model::detail
