#pragma once
// The address of a load or store as a linear form of IR values plus a constant. Two accesses whose
// terms agree differ by a constant: an unrolled loop's walk over consecutive words. Banking
// (memories.cpp), load/store-unit sharing and address arithmetic (resources.cpp) group accesses by
// these forms. Internal to the estimator.
#include <cstdint>
#include <map>

namespace llvm {
class Instruction;
class Value;
}  // namespace llvm

namespace threefold::model::detail {

struct LinearAddress {
  std::map<const llvm::Value*, int64_t> terms;  // value -> coefficient
  int64_t constant = 0;
};

// The last GEP index of a load's or store's pointer as a linear form (the pointer itself, with
// coefficient 1, when it is no GEP).
LinearAddress address_of(const llvm::Instruction& access);

}  // namespace threefold::model::detail
