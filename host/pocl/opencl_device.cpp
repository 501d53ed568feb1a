#include "pocl/opencl_device.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <vector>

#include "support/source_paths.hpp"

namespace threefold {

OpenClDevice& OpenClDevice::instance() {
  static OpenClDevice device;
  return device;
}

OpenClDevice::OpenClDevice() {
  setenv("POCL_MAX_PTHREAD_COUNT", "4", 0);
  const auto cache = threefold_cache_dir() / "pocl";
  std::filesystem::create_directories(cache);
  setenv("POCL_CACHE_DIR", cache.c_str(), 0);

  cl_uint platforms = 0;
  cl_int status = clGetPlatformIDs(0, nullptr, &platforms);
  if (status != CL_SUCCESS || platforms == 0)
    throw OpenClError("clGetPlatformIDs", status == CL_SUCCESS ? CL_DEVICE_NOT_FOUND : status,
                      "no OpenCL platform: is pocl-opencl-icd installed (scripts/setup-deps.sh)?");
  std::vector<cl_platform_id> ids(platforms);
  cl_check(clGetPlatformIDs(platforms, ids.data(), nullptr), "clGetPlatformIDs");
  for (cl_platform_id platform : ids) {
    if (clGetDeviceIDs(platform, CL_DEVICE_TYPE_ALL, 1, &device_, nullptr) != CL_SUCCESS) continue;
    read_host_pipe_ = reinterpret_cast<ReadPipeFn>(
        clGetExtensionFunctionAddressForPlatform(platform, "clReadPipeIntelFPGA"));
    write_host_pipe_ = reinterpret_cast<WritePipeFn>(
        clGetExtensionFunctionAddressForPlatform(platform, "clWritePipeIntelFPGA"));
    if (!read_host_pipe_ || !write_host_pipe_)
      read_host_pipe_ = nullptr, write_host_pipe_ = nullptr;
    break;
  }
  if (!device_) throw OpenClError("clGetDeviceIDs", CL_DEVICE_NOT_FOUND);
  char name[256] = {};
  cl_check(clGetDeviceInfo(device_, CL_DEVICE_NAME, sizeof name - 1, name, nullptr),
           "clGetDeviceInfo");
  name_ = name;
  cl_uint units = 1;
  cl_check(clGetDeviceInfo(device_, CL_DEVICE_MAX_COMPUTE_UNITS, sizeof units, &units, nullptr),
           "clGetDeviceInfo");
  compute_units_ = int(units);
  context_ = ClContext(clCreateContext(nullptr, 1, &device_, nullptr, nullptr, &status));
  cl_check(status, "clCreateContext");
}

cl_program OpenClDevice::program(const std::string& source, const std::string& options) {
  const std::string key = options + "\n" + source;
  if (auto it = programs_.find(key); it != programs_.end()) return it->second.get();
  cl_int status;
  const char* text = source.c_str();
  ClProgram program(clCreateProgramWithSource(context(), 1, &text, nullptr, &status));
  cl_check(status, "clCreateProgramWithSource");
  status = clBuildProgram(program.get(), 1, &device_, options.c_str(), nullptr, nullptr);
  if (status != CL_SUCCESS) {
    size_t size = 0;
    clGetProgramBuildInfo(program.get(), device_, CL_PROGRAM_BUILD_LOG, 0, nullptr, &size);
    std::string log(size, '\0');
    clGetProgramBuildInfo(program.get(), device_, CL_PROGRAM_BUILD_LOG, size, log.data(), nullptr);
    throw OpenClError("clBuildProgram", status, fmt::format("options: {}\n{}", options, log));
  }
  return programs_.emplace(key, std::move(program)).first->second.get();
}

ClQueue OpenClDevice::make_queue() const {
  cl_int status;
  ClQueue queue(clCreateCommandQueueWithProperties(context(), device_, nullptr, &status));
  cl_check(status, "clCreateCommandQueueWithProperties");
  return queue;
}

ClBuffer OpenClDevice::make_buffer(size_t bytes, cl_mem_flags flags) const {
  cl_int status;
  ClBuffer buffer(clCreateBuffer(context(), flags, std::max<size_t>(bytes, 16), nullptr, &status));
  cl_check(status, "clCreateBuffer");
  return buffer;
}

ClBuffer OpenClDevice::make_host_pipe(bool host_writes, size_t bytes, int depth) const {
  cl_int status;
  ClBuffer pipe(clCreatePipe(context(),
                             host_writes ? CL_MEM_HOST_WRITE_ONLY : CL_MEM_HOST_READ_ONLY,
                             cl_uint(bytes), cl_uint(depth), nullptr, &status));
  cl_check(status, "clCreatePipe");
  return pipe;
}

void enqueue_task(cl_command_queue queue, cl_kernel kernel) {
  const size_t one = 1;
  cl_check(clEnqueueNDRangeKernel(queue, kernel, 1, nullptr, &one, &one, 0, nullptr, nullptr),
           "clEnqueueNDRangeKernel");
}

}  // namespace threefold
