#pragma once
// Global-memory bounds checks for the native builds of users' kernels: each load and store a
// kernel makes through one of its __global pointer parameters calls
//
//   extern "C" void tf_rt_bounds_check(const void* base, const void* address, uint64_t bytes,
//                                      int site);
//
// (`base` is the parameter's value: in a kernel the start of the buffer the host bound to it, in
// a helper function a pointer into one). An access outside the buffer `base` points into throws
// OutOfBoundsError naming the kernel (or helper), the buffer, the index and the source line,
// before the access happens. Buffers are registered by the backend for the run; a base in no
// registered buffer is not checked.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" void tf_rt_bounds_check(const void* base, const void* address, uint64_t bytes, int site);
// Before an integer division or remainder: throws DivisionError for a divisor of zero and for
// the signed minimum divided by -1 (both kill the process with SIGFPE on x86), naming the
// kernel (or helper) and the line. Its sites are the access sites below.
extern "C" void tf_rt_division_check(long dividend, long divisor, int is_signed, int bits,
                                     int site);

namespace threefold::runtime {

class OutOfBoundsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DivisionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct AccessSite {
  std::string function, parameter, location;  // the kernel or helper making the access
  bool store = false;
  bool helper = false;
};

// The buffers and access sites of the current run (one run at a time per process).
void set_access_sites(std::vector<AccessSite> sites);
void register_buffer(const void* begin, uint64_t bytes, std::string name, uint64_t element_bytes);
void clear_buffers();

}  // namespace threefold::runtime
