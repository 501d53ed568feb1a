#pragma once
// The OpenCL device threefold runs kernels on (PoCL's CPU device here), its context, and the
// programs built for it: each (source, options) is built once per process; PoCL's own kernel
// cache ($POCL_CACHE_DIR) keeps the binaries between processes.
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "pocl/opencl_error.hpp"

namespace threefold {

// RAII for OpenCL objects.
template <typename T, cl_int (*Release)(T)>
class ClHandle {
 public:
  ClHandle() = default;
  explicit ClHandle(T handle) : handle_(handle) {}
  ClHandle(ClHandle&& other) noexcept : handle_(std::exchange(other.handle_, nullptr)) {}
  ClHandle& operator=(ClHandle&& other) noexcept {
    std::swap(handle_, other.handle_);
    return *this;
  }
  ~ClHandle() {
    if (handle_) Release(handle_);
  }
  T get() const { return handle_; }

 private:
  T handle_ = nullptr;
};
using ClProgram = ClHandle<cl_program, clReleaseProgram>;
using ClKernel = ClHandle<cl_kernel, clReleaseKernel>;
using ClBuffer = ClHandle<cl_mem, clReleaseMemObject>;
using ClQueue = ClHandle<cl_command_queue, clReleaseCommandQueue>;
using ClContext = ClHandle<cl_context, clReleaseContext>;

// The host pipe calls' codes (the SDK's CL/cl_ext_intelfpga.h: CL_PIPE_FULL, CL_PIPE_EMPTY).
inline constexpr cl_int host_pipe_full = -1111, host_pipe_empty = -1112;

class OpenClDevice {
 public:
  // PoCL reads its settings at start-up: before the first call, this sets
  // POCL_MAX_PTHREAD_COUNT (one worker per concurrently spinning kernel; default 4) and
  // POCL_CACHE_DIR (default <threefold cache>/pocl) unless the environment already has them.
  static OpenClDevice& instance();

  cl_context context() const { return context_.get(); }
  cl_device_id device() const { return device_; }
  const std::string& name() const { return name_; }
  // Worker threads: how many single-work-item kernels can run at the same time.
  int compute_units() const { return compute_units_; }

  // The SDK's host pipe functions (cl_intel_fpga_host_pipe) where the platform has them (the
  // Intel FPGA SDK's, the threefold platform), else nullptr: PoCL has none.
  using ReadPipeFn = cl_int(CL_API_CALL*)(cl_mem pipe, void* ptr);
  using WritePipeFn = cl_int(CL_API_CALL*)(cl_mem pipe, const void* ptr);
  ReadPipeFn read_host_pipe() const { return read_host_pipe_; }
  WritePipeFn write_host_pipe() const { return write_host_pipe_; }
  // A host pipe of `depth` values of `bytes` each, the host reading (or writing) it.
  ClBuffer make_host_pipe(bool host_writes, size_t bytes, int depth) const;

  // Builds (once) and returns the program; throws with the build log on failure.
  cl_program program(const std::string& source, const std::string& options);
  ClQueue make_queue() const;
  ClBuffer make_buffer(size_t bytes, cl_mem_flags flags = CL_MEM_READ_WRITE) const;

 private:
  OpenClDevice();
  cl_device_id device_ = nullptr;
  ClContext context_;
  std::string name_;
  int compute_units_ = 1;
  ReadPipeFn read_host_pipe_ = nullptr;
  WritePipeFn write_host_pipe_ = nullptr;
  std::map<std::string, ClProgram> programs_;
};

// Sets kernel arguments in order.
template <typename... Args>
void set_kernel_args(cl_kernel kernel, const Args&... args) {
  cl_uint index = 0;
  (cl_check(clSetKernelArg(kernel, index++, sizeof(Args), &args), "clSetKernelArg"), ...);
}

// Enqueues a single-work-item kernel (an NDRange of one work-item, like the paper's host).
void enqueue_task(cl_command_queue queue, cl_kernel kernel);

}  // namespace threefold
