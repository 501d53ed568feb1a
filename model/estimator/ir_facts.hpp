#pragma once
// What the estimator reads off one instruction or value of kernel IR: widths in bits, the memory
// a load or store touches, and the names reports give memories and kernel arguments. No figure of
// the cost model is here. Internal to the estimator.
#include <functional>
#include <optional>
#include <string>

namespace llvm {
class DataLayout;
class Function;
class Instruction;
class Type;
class Value;
}  // namespace llvm

namespace threefold::model::detail {

// Bits of a value of `type`; 0 for void and labels, 32 for a pointer (an address into a memory of
// at most 2^32 words).
int bits_of(llvm::Type* type, const llvm::DataLayout& layout);

// A channel read or write, by its cost-table class (op_class in ir_queries.hpp).
bool is_channel_class(const std::string& cls);

// Lanes of a vector type (1 for a scalar) and the bits of one lane.
int lanes_of(llvm::Type* type);
int lane_bits_of(llvm::Type* type, const llvm::DataLayout& layout);

// The width an operation works on: its operands' for a compare, the stored or sent value's for a
// store or channel write, the received value's for a (non-blocking) channel read, else its result.
int operation_bits(const llvm::Instruction& inst, const llvm::DataLayout& layout);
// The lanes of that width: a vector operation is priced per lane.
int operation_lanes(const llvm::Instruction& inst);
llvm::Type* operation_type(const llvm::Instruction& inst);

// What a load or store touches: an on-chip memory (a program-scope array: the kernel's
// persistent memories; a __local array or __local pointer argument; a private array), or global
// memory through a kernel argument (__global, or __constant through the constant cache).
struct MemoryAccess {
  const llvm::Value* object = nullptr;
  bool local = false;
  bool constant = false;  // a __constant pointer argument
  bool store = false;
};

// The SPIR address spaces of OpenCL C (clang's spir64 target).
inline constexpr unsigned constant_address_space = 2;
inline constexpr unsigned local_address_space = 3;

// nullopt for what is not a load or a store.
std::optional<MemoryAccess> memory_access(const llvm::Instruction& inst);

// The pointer operand of a load or a store.
const llvm::Value* pointer_of(const llvm::Instruction& inst);

// "file:line" of an instruction, or "(no line)".
std::string line_of(const llvm::Instruction& inst);

// An atomic's pointer operand: of an atomicrmw or cmpxchg, or a call's first argument (an
// atomic built-in; callers know the call is one).
const llvm::Value* atomic_pointer(const llvm::Instruction& inst);

// Whether `value` is computed (through operands, within the function) from an instruction
// `is_source` accepts; past 4,096 values the walk stops and answers `when_too_far`.
bool computed_from(const llvm::Value* value,
                   const std::function<bool(const llvm::Instruction&)>& is_source,
                   bool when_too_far = false);

// A memory's or channel's name: its IR name, the kernel argument's source name, or a placeholder.
std::string object_name(const llvm::Value* object, const llvm::Function& kernel);

}  // namespace threefold::model::detail
