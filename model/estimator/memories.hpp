#pragma once
// Local memories: every program-scope array a kernel loads or stores, with its words and width,
// its banking, its read and write ports per bank, its replicates (single or double pumped) and
// their cost in M20K blocks, bits and port logic. Internal to the estimator.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "estimator/analysis.hpp"
#include "estimator/estimate.hpp"

namespace llvm {
class Function;
class Loop;
class LoopInfo;
class Value;
}  // namespace llvm

namespace threefold::model::detail {

// Fewest M20K blocks for depth x width over the device's shapes (also a channel's FIFO).
double m20k_blocks_for(uint64_t depth, int width, const Device& device);

// A private array the SDK keeps in registers: an alloca within the register limit (its
// read-modify-write is a register's feedback, not a memory's).
bool private_array_in_registers(const llvm::Value& object, const Analysis& a);

// A loop level whose accesses to a memory outnumber the ports it has: they take turns through
// an arbiter, so an iteration (or, outside every loop, a work-item) starts every `ii` cycles.
struct PortLimit {
  int ii = 1;
  std::string reason;
};
using PortLimits = std::map<const llvm::Loop*, PortLimit>;  // nullptr: the straight-line code

struct MemoriesEstimate {
  std::vector<MemoryEstimate> memories;  // one per on-chip memory, in the order of first access
  PortLimits port_limits;                // the slowest memory's, per level
};

MemoriesEstimate estimate_memories(const llvm::Function& f, const llvm::LoopInfo& loops,
                                   const Analysis& a);

}  // namespace threefold::model::detail
