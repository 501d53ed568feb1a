#pragma once
// The host's side of the rings the pocl build of a user's kernel file runs its channels and host
// pipes on (the layout and the kernels' side: sdk_pocl_prelude.h). One fine-grained SVM
// allocation with atomics, so the host reads the rings' indices, blocked counts and lines while
// the kernels run, and sets the stop flag, with plain atomic operations.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "pocl/opencl_error.hpp"

namespace threefold {

// Mirrors of the prelude's __tf_control and __tf_ring (OpenCL's int, uint and ulong are 32, 32
// and 64 bits; atomic_int and atomic_uint have their sizes).
struct PoclRingControl {
  int32_t stop, error, error_line, error_value;
  uint32_t rings;
  uint32_t reserved[11];
};
struct PoclRingHeader {
  int32_t lock;
  uint32_t head, tail;
  int32_t blocked_reads, blocked_writes, read_line, write_line;
  uint32_t max_fill;
  uint32_t capacity, value_bytes;
  uint64_t data;
  uint32_t reserved[4];
};
static_assert(sizeof(PoclRingControl) == 64 && sizeof(PoclRingHeader) == 64);
inline constexpr int pocl_error_unknown_ring = 1, pocl_error_value_size = 2;

struct PoclRingSpec {
  std::string name;  // "ch", "ch[2]", or a host pipe's argument name
  uint32_t value_bytes = 4;
  uint64_t min_capacity = 1;  // rounded up to a power of two
};

// One ring's state as the host last read it.
struct PoclRingState {
  uint32_t head = 0, tail = 0, capacity = 0, max_fill = 0;
  int blocked_reads = 0, blocked_writes = 0, read_line = 0, write_line = 0;
  uint32_t fill() const { return tail - head; }
};

class PoclRings {
 public:
  PoclRings(cl_context context, std::vector<PoclRingSpec> rings);
  PoclRings(const PoclRings&) = delete;
  PoclRings& operator=(const PoclRings&) = delete;
  ~PoclRings();

  void* base() const { return base_; }
  size_t size() const { return specs_.size(); }
  const PoclRingSpec& spec(size_t ring) const { return specs_[ring]; }

  // Before the kernels run: appends the values (back to back); throws when they do not fit.
  void push(size_t ring, std::span<const std::byte> values);
  // After the kernels stopped: takes up to `count` values.
  std::vector<std::byte> pop(size_t ring, uint64_t count);

  PoclRingState state(size_t ring) const;
  // Values written to and read from every ring so far: changes whenever any operation completes.
  uint64_t operations() const;
  void stop();
  struct Error {
    int code = 0, line = 0, value = 0;
  };
  std::optional<Error> error() const;
 private:
  PoclRingControl& control() const { return *static_cast<PoclRingControl*>(base_); }
  PoclRingHeader& header(size_t ring) const {
    return static_cast<PoclRingHeader*>(base_)[ring + 1];
  }
  std::byte* slot(size_t ring, uint32_t position) const;

  cl_context context_;
  std::vector<PoclRingSpec> specs_;
  void* base_ = nullptr;
};

}  // namespace threefold
