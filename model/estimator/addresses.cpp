// Addresses as linear forms (addresses.hpp): through extensions, adds, subtracts, ors with a
// constant, and multiplies and shifts by constants, to at most 16 levels.
#include "estimator/addresses.hpp"

#include <llvm/IR/Constants.h>
#include <llvm/IR/Instructions.h>

#include "estimator/ir_facts.hpp"

namespace threefold::model::detail {

namespace {

void accumulate_linear(const llvm::Value* v, int64_t scale, LinearAddress& out, int depth = 0);

// A binary operator folded into `out`; false when it is not linear in its operands.
bool accumulate_binary(const llvm::BinaryOperator& bin, int64_t scale, LinearAddress& out,
                       int depth) {
  auto* rhs_constant = llvm::dyn_cast<llvm::ConstantInt>(bin.getOperand(1));
  switch (bin.getOpcode()) {
    case llvm::Instruction::Add:
    // instcombine writes base + k as `or` when it knows the bits are disjoint.
    case llvm::Instruction::Or:
      if (bin.getOpcode() == llvm::Instruction::Or && !rhs_constant) return false;
      accumulate_linear(bin.getOperand(0), scale, out, depth + 1);
      accumulate_linear(bin.getOperand(1), scale, out, depth + 1);
      return true;
    case llvm::Instruction::Sub:
      accumulate_linear(bin.getOperand(0), scale, out, depth + 1);
      accumulate_linear(bin.getOperand(1), -scale, out, depth + 1);
      return true;
    case llvm::Instruction::Mul:
      if (!rhs_constant) return false;
      accumulate_linear(bin.getOperand(0), scale * rhs_constant->getSExtValue(), out, depth + 1);
      return true;
    case llvm::Instruction::Shl:
      if (!rhs_constant) return false;
      accumulate_linear(bin.getOperand(0), scale << rhs_constant->getZExtValue(), out, depth + 1);
      return true;
    default:
      return false;
  }
}

void accumulate_linear(const llvm::Value* v, int64_t scale, LinearAddress& out, int depth) {
  if (auto* c = llvm::dyn_cast<llvm::ConstantInt>(v)) {
    out.constant += scale * c->getSExtValue();
    return;
  }
  if (depth < 16) {
    if (auto* cast = llvm::dyn_cast<llvm::CastInst>(v);
        cast && (llvm::isa<llvm::SExtInst>(cast) || llvm::isa<llvm::ZExtInst>(cast)))
      return accumulate_linear(cast->getOperand(0), scale, out, depth + 1);
    if (auto* bin = llvm::dyn_cast<llvm::BinaryOperator>(v))
      if (accumulate_binary(*bin, scale, out, depth)) return;
  }
  if ((out.terms[v] += scale) == 0) out.terms.erase(v);
}

}  // namespace

LinearAddress address_of(const llvm::Instruction& access) {
  LinearAddress a;
  auto* gep = llvm::dyn_cast<llvm::GetElementPtrInst>(pointer_of(access));
  if (!gep || gep->getNumIndices() == 0) {
    a.terms[pointer_of(access)] = 1;
    return a;
  }
  accumulate_linear(gep->getOperand(gep->getNumOperands() - 1), 1, a);
  return a;
}

}  // namespace threefold::model::detail
