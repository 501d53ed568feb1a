#include "runtime/bounds_check.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <map>
#include <mutex>
#include <shared_mutex>

namespace threefold::runtime {
namespace {

struct Buffer {
  uint64_t bytes = 0;
  std::string name;
  uint64_t element_bytes = 1;
};

// Written between runs, read by every checked access of every kernel thread: readers share it.
std::shared_mutex registry_mutex;
std::map<const void*, Buffer> buffers;  // by start address
std::vector<AccessSite> access_sites;

}  // namespace

void set_access_sites(std::vector<AccessSite> sites) {
  const std::lock_guard lock(registry_mutex);
  access_sites = std::move(sites);
}

void register_buffer(const void* begin, uint64_t bytes, std::string name, uint64_t element_bytes) {
  const std::lock_guard lock(registry_mutex);
  buffers[begin] = {bytes, std::move(name), element_bytes == 0 ? 1 : element_bytes};
}

void clear_buffers() {
  const std::lock_guard lock(registry_mutex);
  buffers.clear();
}

}  // namespace threefold::runtime

extern "C" void tf_rt_bounds_check(const void* base, const void* address, uint64_t bytes,
                                   int site) {
  using namespace threefold::runtime;
  const std::shared_lock lock(registry_mutex);
  // The buffer whose bytes (or end) `base` points at.
  auto found = buffers.upper_bound(base);
  if (found == buffers.begin()) return;
  --found;
  const char* begin = static_cast<const char*>(found->first);
  const Buffer& buffer = found->second;
  if (static_cast<const char*>(base) > begin + buffer.bytes) return;
  const auto offset = static_cast<const char*>(address) - begin;
  if (offset >= 0 && uint64_t(offset) + bytes <= buffer.bytes) return;
  const AccessSite unknown{"?", "?", "?", false, false};
  const AccessSite& s =
      site >= 0 && size_t(site) < access_sites.size() ? access_sites[size_t(site)] : unknown;
  const int64_t index =
      offset >= 0
          ? offset / int64_t(buffer.element_bytes)
          : -((-offset + int64_t(buffer.element_bytes) - 1) / int64_t(buffer.element_bytes));
  throw OutOfBoundsError(fmt::format(
      "{}: {} {} {} buffer '{}' (parameter {}) at index {}, outside its {} elements", s.location,
      s.helper ? "helper function" : "kernel", s.function, s.store ? "writes" : "reads",
      buffer.name, s.parameter, index, buffer.bytes / buffer.element_bytes));
}

extern "C" void tf_rt_division_check(long dividend, long divisor, int is_signed, int bits,
                                     int site) {
  using namespace threefold::runtime;
  const bool overflow = is_signed && divisor == -1 && bits >= 2 && bits <= 64 &&
                        dividend == (bits == 64 ? INT64_MIN : -(int64_t(1) << (bits - 1)));
  if (divisor != 0 && !overflow) return;
  const std::shared_lock lock(registry_mutex);
  const AccessSite unknown{"?", "", "?", false, false};
  const AccessSite& s =
      site >= 0 && size_t(site) < access_sites.size() ? access_sites[size_t(site)] : unknown;
  const char* who = s.helper ? "helper function" : "kernel";
  if (divisor == 0)
    throw DivisionError(fmt::format("{}: {} {} divides {} by zero (an integer division)",
                                    s.location, who, s.function, dividend));
  throw DivisionError(
      fmt::format("{}: {} {} divides {} by -1, which overflows {}-bit signed integers", s.location,
                  who, s.function, dividend, bits));
}
