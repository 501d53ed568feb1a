// Channel FIFOs (channel_fifos.hpp), from the kernels' channel operations, the channels' depths
// the front end recorded (frontend/channel_lowering.hpp), the device's register-FIFO limit and
// M20K shapes (model/data/device_*.json) and the cost model's FIFO control
// (model/data/*_costs.json).
#include "estimator/channel_fifos.hpp"

#include <llvm/Analysis/ValueTracking.h>
#include <llvm/IR/Constants.h>
#include <llvm/IR/GlobalVariable.h>
#include <llvm/IR/Instructions.h>

#include <algorithm>
#include <optional>

#include "estimator/ir_facts.hpp"
#include "estimator/ir_queries.hpp"
#include "estimator/memories.hpp"
#include "estimator/resources.hpp"
#include "frontend/channel_lowering.hpp"

namespace threefold::model::detail {

namespace {

// The depth a channel's global declares: its channel metadata, else its initializer's first
// field; nullopt for a host pipe (a kernel argument) or a global with neither.
std::optional<int> declared_depth(const llvm::Value* object) {
  auto* global = llvm::dyn_cast<llvm::GlobalVariable>(object);
  if (global && global->getMetadata(channel_metadata))
    return int(llvm::mdconst::extract<llvm::ConstantInt>(
                   global->getMetadata(channel_metadata)->getOperand(0))
                   ->getSExtValue());
  if (global && global->hasInitializer())
    if (auto* init = llvm::dyn_cast<llvm::ConstantStruct>(global->getInitializer()))
      return int(llvm::cast<llvm::ConstantInt>(init->getOperand(0))->getSExtValue());
  return std::nullopt;
}

void add_end(std::vector<std::string>& side, const std::string& kernel) {
  if (std::find(side.begin(), side.end(), kernel) == side.end()) side.push_back(kernel);
}

void record_channel_end(const llvm::Instruction& inst, bool write, const llvm::Function& f,
                        const Analysis& a, ChannelMap& channels) {
  const llvm::Value* object = llvm::getUnderlyingObject(inst.getOperand(0), 32);
  const std::string name = object_name(object, f);
  ChannelEstimate& c = channels[name];
  c.name = name;
  if (const auto depth = declared_depth(object)) c.depth = *depth;
  c.width_bits = operation_bits(inst, a.layout);
  add_end(write ? c.writers : c.readers, f.getName().str());
  if (llvm::isa<llvm::Argument>(object)) {
    c.host_pipe = true;
    auto& host_side = write ? c.readers : c.writers;
    if (host_side.empty()) host_side.push_back("host");
  }
}

void implement(ChannelEstimate& c, const Analysis& a) {
  const double bits = double(c.width_bits) * c.depth;
  if (c.host_pipe) {
    c.implementation = "host pipe";
  } else if (bits <= a.device.register_fifo_max_bits) {
    c.implementation = "registers";
    c.resources.registers = bits;
  } else {
    c.implementation = "M20K";
    c.resources.m20k_blocks = m20k_blocks_for(uint64_t(c.depth), c.width_bits, a.device);
    c.resources.m20k_bits = bits;
  }
  c.resources.alms += a.costs.fifo_control_alms;
  c.resources.registers += a.costs.fifo_control_registers;
  c.resources.alms += register_only_alms(c.resources, a);
}

}  // namespace

void record_channel_ends(const llvm::Function& f, const Analysis& a, ChannelMap& channels) {
  for (const llvm::BasicBlock& block : f)
    for (const llvm::Instruction& inst : block) {
      const std::string cls = op_class(inst);
      if (is_channel_class(cls)) record_channel_end(inst, cls == "channel_write", f, a, channels);
    }
}

std::vector<ChannelEstimate> implement_channels(const ChannelMap& channels, const Analysis& a) {
  std::vector<ChannelEstimate> implemented;
  for (const auto& [name, c] : channels) {
    implemented.push_back(c);
    implement(implemented.back(), a);
  }
  return implemented;
}

}  // namespace threefold::model::detail
