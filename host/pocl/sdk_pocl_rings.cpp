#include "pocl/sdk_pocl_rings.hpp"

#include <fmt/format.h>

#include <atomic>
#include <bit>
#include <cstring>
#include <stdexcept>

namespace threefold {
namespace {

// The kernels' rings may not take more than this together.
constexpr uint64_t max_bytes = uint64_t(1) << 30;
constexpr uint64_t slot_alignment = 128;

template <typename T>
T load(T& field) {
  return std::atomic_ref<T>(field).load(std::memory_order_seq_cst);
}

}  // namespace

PoclRings::PoclRings(cl_context context, std::vector<PoclRingSpec> rings)
    : context_(context), specs_(std::move(rings)) {
  uint64_t offset = sizeof(PoclRingControl) + specs_.size() * sizeof(PoclRingHeader);
  std::vector<PoclRingHeader> headers(specs_.size());
  for (size_t i = 0; i < specs_.size(); ++i) {
    const PoclRingSpec& spec = specs_[i];
    if (spec.value_bytes == 0)
      throw std::invalid_argument(fmt::format("pocl: ring {} has values of 0 bytes", spec.name));
    const uint64_t capacity = std::bit_ceil(std::max<uint64_t>(spec.min_capacity, 1));
    offset = (offset + slot_alignment - 1) / slot_alignment * slot_alignment;
    headers[i].capacity = uint32_t(capacity);
    headers[i].value_bytes = spec.value_bytes;
    headers[i].data = offset;
    offset += capacity * spec.value_bytes;
    if (capacity > (uint64_t(1) << 31) || offset > max_bytes)
      throw std::invalid_argument(fmt::format(
          "pocl: the rings for the channels and host pipes need more than {} MiB (at {}: {} "
          "values of {} bytes)",
          max_bytes >> 20, spec.name, capacity, spec.value_bytes));
  }
  base_ =
      clSVMAlloc(context_, CL_MEM_READ_WRITE | CL_MEM_SVM_FINE_GRAIN_BUFFER | CL_MEM_SVM_ATOMICS,
                 std::max<uint64_t>(offset, 256), 128);
  if (!base_)
    throw OpenClError("clSVMAlloc", CL_OUT_OF_RESOURCES,
                      "pocl: the rings need fine-grained shared virtual memory with atomics");
  std::memset(base_, 0, offset);
  control().rings = uint32_t(specs_.size());
  for (size_t i = 0; i < specs_.size(); ++i) header(i) = headers[i];
}

PoclRings::~PoclRings() {
  if (base_) clSVMFree(context_, base_);
}

std::byte* PoclRings::slot(size_t ring, uint32_t position) const {
  const PoclRingHeader& h = header(ring);
  return static_cast<std::byte*>(base_) + h.data +
         uint64_t(position & (h.capacity - 1)) * h.value_bytes;
}

void PoclRings::push(size_t ring, std::span<const std::byte> values) {
  PoclRingHeader& h = header(ring);
  const uint64_t count = values.size() / h.value_bytes;
  if (uint64_t(h.tail - h.head) + count > h.capacity)
    throw std::logic_error(fmt::format("pocl: {} values do not fit ring {} ({} values)", count,
                                       specs_[ring].name, h.capacity));
  for (uint64_t n = 0; n < count; ++n) {
    std::memcpy(slot(ring, h.tail), values.data() + n * h.value_bytes, h.value_bytes);
    ++h.tail;
  }
  h.max_fill = std::max(h.max_fill, h.tail - h.head);
}

std::vector<std::byte> PoclRings::pop(size_t ring, uint64_t count) {
  PoclRingHeader& h = header(ring);
  std::vector<std::byte> out;
  for (uint64_t n = 0; n < count && h.head != h.tail; ++n, ++h.head) {
    const std::byte* from = slot(ring, h.head);
    out.insert(out.end(), from, from + h.value_bytes);
  }
  return out;
}

PoclRingState PoclRings::state(size_t ring) const {
  PoclRingHeader& h = header(ring);
  PoclRingState s;
  s.blocked_reads = load(h.blocked_reads);
  s.blocked_writes = load(h.blocked_writes);
  s.read_line = load(h.read_line);
  s.write_line = load(h.write_line);
  s.head = load(h.head);
  s.tail = load(h.tail);
  s.max_fill = load(h.max_fill);
  s.capacity = h.capacity;
  return s;
}

uint64_t PoclRings::operations() const {
  uint64_t total = 0;
  for (size_t i = 0; i < specs_.size(); ++i) total += load(header(i).head) + load(header(i).tail);
  return total;
}

void PoclRings::stop() {
  std::atomic_ref<int32_t>(control().stop).store(1, std::memory_order_seq_cst);
}

std::optional<PoclRings::Error> PoclRings::error() const {
  const int code = load(control().error);
  if (code == 0) return std::nullopt;
  return Error{code, load(control().error_line), load(control().error_value)};
}

}  // namespace threefold
