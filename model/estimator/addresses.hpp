#pragma once
// The address of a load or store as a linear form of IR values plus a constant. Two accesses whose
// terms agree differ by a constant: an unrolled loop's walk over consecutive words. Banking
// (memories.cpp), load/store-unit sharing and address arithmetic (resources.cpp) group accesses by
// these forms. Internal to the estimator.
#include <cstdint>
#include <map>
#include <optional>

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

// Whether `value` is computed (through operands, within the function) from a work-item id that
// differs between SIMD lanes: get_global_id or get_local_id of dimension 0 (the lanes are
// consecutive work-items of dimension 0), or of a dimension not known.
bool depends_on_lane(const llvm::Value& value);

// How an address differs between adjacent SIMD lanes: by `stride` elements (0: every lane
// touches the same element); nullopt when the lanes' addresses are not a linear walk (through a
// loaded value, a product of ids, ...).
std::optional<int64_t> lane_stride(const LinearAddress& address);

}  // namespace threefold::model::detail
