#pragma once
// The OpenCL objects of the threefold platform as the ICD loader sees them: each starts with the
// vendor dispatch table (cl_khr_icd), then what the platform keeps. Objects are never freed
// while the process runs: a released one stays as a tombstone, so a host program that uses it
// again gets the error code (CL_INVALID_MEM_OBJECT, ...) instead of reading freed memory.
#include "platform/opencl_api.hpp"

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "frontend/sdk_program.hpp"
#include "platform/device_session.hpp"

struct _cl_platform_id {
  cl_icd_dispatch* dispatch = nullptr;
};

struct _cl_device_id {
  cl_icd_dispatch* dispatch = nullptr;
  threefold::platform::DeviceKind kind;
};

// What every object but the platform and devices has: a reference count and a liveness flag.
struct ClCounted {
  cl_uint references = 1;
  bool alive = true;
};

struct _cl_context {
  cl_icd_dispatch* dispatch = nullptr;
  ClCounted count;
  std::vector<cl_device_id> devices;
  std::vector<cl_context_properties> properties;  // as given, 0-terminated (or empty)
  // One session per device of the context: its pending commands and modelled time.
  std::map<cl_device_id, std::unique_ptr<threefold::platform::DeviceSession>> sessions;
  threefold::platform::DeviceSession& session(cl_device_id device);
};

struct _cl_command_queue {
  cl_icd_dispatch* dispatch = nullptr;
  ClCounted count;
  cl_context context = nullptr;
  cl_device_id device = nullptr;
  cl_command_queue_properties properties = 0;
  int queue_index = 0;  // the session's queue (an out-of-order queue: a fresh one per command)
  std::vector<cl_event> issued;     // its commands' events (a barrier on it waits for these)
  cl_event last_barrier = nullptr;  // out of order: every later command waits for it
  bool out_of_order() const { return properties & CL_QUEUE_OUT_OF_ORDER_EXEC_MODE_ENABLE; }
  bool profiling() const { return properties & CL_QUEUE_PROFILING_ENABLE; }
};

// A pipe (clCreatePipe) has no storage. With CL_MEM_HOST_WRITE_ONLY or _READ_ONLY it is a host
// pipe: bound to a kernel's intel_host_accessible pipe, the host writes or reads it value by
// value (clWritePipeIntelFPGA, clReadPipeIntelFPGA) while that kernel runs.
struct ClPipe {
  cl_uint packet_bytes = 0, max_packets = 0;
  std::deque<std::vector<std::byte>> left;  // written by a run that ended before the host read
  // Written by the host before its kernel runs (up to max_packets, as the SDK's runtime keeps
  // them); they go first when it starts.
  std::deque<std::vector<std::byte>> early;
  int unbound_calls = 0;    // calls in a row that found no kernel bound to it
  std::string stream_name;  // the runs' name for it: its parameter's, made unique (set_kernel_arg)
};

struct _cl_mem {
  cl_icd_dispatch* dispatch = nullptr;
  ClCounted count;
  cl_context context = nullptr;
  cl_mem_flags flags = 0;
  size_t size_bytes = 0;
  void* host_ptr = nullptr;  // CL_MEM_USE_HOST_PTR's memory (the storage then)
  struct AlignedDelete {
    void operator()(std::byte* p) const { ::operator delete[](p, std::align_val_t(64)); }
  };
  std::unique_ptr<std::byte[], AlignedDelete> owned;  // otherwise the storage
  std::byte* storage = nullptr;
  cl_uint holds = 0;  // commands not run yet that use it: its memory lives until they have
  cl_uint map_count = 0;
  std::multimap<std::byte*, std::pair<size_t, cl_map_flags>> maps;  // mapped regions by pointer
  std::vector<std::pair<void (*)(cl_mem, void*), void*>> destructor_callbacks;
  std::optional<ClPipe> pipe;  // a pipe (clCreatePipe) has no storage
};

struct _cl_program {
  cl_icd_dispatch* dispatch = nullptr;
  ClCounted count;
  cl_context context = nullptr;
  std::vector<cl_device_id> devices;
  std::string source_text;                                   // clCreateProgramWithSource
  std::vector<unsigned char> binary;                         // clCreateProgramWithBinary (an .aocx)
  std::shared_ptr<threefold::platform::BuiltProgram> built;  // after a successful build
  cl_build_status build_status = CL_BUILD_NONE;
  std::string build_options, build_log;
  cl_uint kernels_attached = 0;  // clBuildProgram must fail with CL_INVALID_OPERATION then
};

struct _cl_kernel {
  cl_icd_dispatch* dispatch = nullptr;
  ClCounted count;
  cl_program program = nullptr;
  const threefold::model::KernelInfo* info = nullptr;
  // Per parameter: set or not, and the value as the launch will take it.
  struct Arg {
    bool set = false;
    threefold::KernelArg arg;
    cl_mem mem = nullptr;  // a buffer argument's memory object (nullptr: a NULL pointer)
  };
  std::vector<Arg> args;
};

struct _cl_event {
  cl_icd_dispatch* dispatch = nullptr;
  ClCounted count;
  cl_context context = nullptr;
  cl_command_queue queue = nullptr;  // nullptr: a user event
  cl_command_type type = 0;
  cl_int status = CL_QUEUED;
  // CL_PROFILING_COMMAND_QUEUED, SUBMIT, START, END, COMPLETE in ns: modelled device time on the
  // model device, the wall clock on the golden one.
  cl_ulong queued_ns = 0, submit_ns = 0, start_ns = 0, end_ns = 0;
  using Callback = threefold::platform::EventCallback;
  std::vector<Callback> callbacks;
};

namespace threefold::platform {

// Every object the platform made, for the validity checks of each call.
enum class ObjectKind { context, queue, mem, program, kernel, event };
void register_object(void* object, ObjectKind kind);
bool is_object(const void* object, ObjectKind kind);

template <typename T>
bool alive(T* object, ObjectKind kind) {
  return object && is_object(object, kind) && object->count.alive;
}
inline bool alive(cl_context c) { return alive(c, ObjectKind::context); }
inline bool alive(cl_command_queue q) { return alive(q, ObjectKind::queue); }
inline bool alive(cl_mem m) { return alive(m, ObjectKind::mem); }
inline bool alive(cl_program p) { return alive(p, ObjectKind::program); }
inline bool alive(cl_kernel k) { return alive(k, ObjectKind::kernel); }
inline bool alive(cl_event e) { return alive(e, ObjectKind::event); }

cl_platform_id the_platform();
// The devices in the order clGetDeviceIDs gives them ($THREEFOLD_DEVICES, default "model,golden").
const std::vector<cl_device_id>& the_devices();
bool is_device(const void* device);

// Reference counting as clRetainXxx / clReleaseXxx do it (without their checks).
void retain_context(cl_context c);
void release_context(cl_context c);
void release_mem(cl_mem m);  // the host's reference
void hold_mem(cl_mem m);     // a command's, until drop_mem
void drop_mem(cl_mem m);
void release_event(cl_event e);

// Writes a clGetXxxInfo answer: CL_INVALID_VALUE when `size` is too small for it.
cl_int answer(size_t size, void* value, size_t* size_ret, const void* data, size_t data_bytes);
template <typename T>
cl_int answer_value(size_t size, void* value, size_t* size_ret, const T& data) {
  return answer(size, value, size_ret, &data, sizeof(T));
}
cl_int answer_string(size_t size, void* value, size_t* size_ret, const std::string& text);

// Sets *errcode_ret when given and returns `result`.
template <typename T>
T with_error(cl_int* errcode_ret, cl_int code, T result) {
  if (errcode_ret) *errcode_ret = code;
  return result;
}

}  // namespace threefold::platform
