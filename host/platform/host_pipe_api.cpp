// Pipes and the SDK's host pipe extension (cl_intel_fpga_host_pipe): clCreatePipe with
// CL_MEM_HOST_WRITE_ONLY or CL_MEM_HOST_READ_ONLY makes a host pipe; bound with clSetKernelArg
// to a kernel's intel_host_accessible pipe, the host writes or reads it one value at a time with
// clWritePipeIntelFPGA / clReadPipeIntelFPGA (found through clGetExtensionFunctionAddress...)
// while the kernel runs. Both are non-blocking: CL_PIPE_FULL, CL_PIPE_EMPTY.
#include <cstring>

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>

#include "platform/api_install.hpp"
#include "platform/cl_objects.hpp"
#include "platform/platform_lock.hpp"

namespace threefold::platform {
namespace {

// The builds' channels carry up to 64 bytes a value (runtime::max_payload_bytes, the cycle
// model's FifoEntry).
constexpr cl_uint max_packet_bytes = 64;

cl_mem CL_API_CALL create_pipe(cl_context c, cl_mem_flags flags, cl_uint packet_bytes,
                               cl_uint packets, const cl_pipe_properties* properties,
                               cl_int* errcode_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(c)) return with_error<cl_mem>(errcode_ret, CL_INVALID_CONTEXT, nullptr);
  // OpenCL 2.0's flags, or exactly one of the two the host pipe extension adds (alone).
  if (flags == 0) flags = CL_MEM_READ_WRITE | CL_MEM_HOST_NO_ACCESS;
  const cl_mem_flags host = CL_MEM_HOST_READ_ONLY | CL_MEM_HOST_WRITE_ONLY;
  const cl_mem_flags standard = CL_MEM_READ_WRITE | CL_MEM_HOST_NO_ACCESS;
  const bool valid = (flags & host)
                         ? (flags == CL_MEM_HOST_READ_ONLY || flags == CL_MEM_HOST_WRITE_ONLY)
                         : (flags & ~standard) == 0;
  if (!valid || properties) return with_error<cl_mem>(errcode_ret, CL_INVALID_VALUE, nullptr);
  if (packet_bytes == 0 || packet_bytes > max_packet_bytes || packets == 0)
    return with_error<cl_mem>(errcode_ret, CL_INVALID_PIPE_SIZE, nullptr);
  auto* m = new _cl_mem();
  m->dispatch = dispatch_table();
  m->context = c;
  m->flags = flags;
  m->pipe.emplace();
  m->pipe->packet_bytes = packet_bytes;
  m->pipe->max_packets = packets;
  register_object(m, ObjectKind::mem);
  retain_context(c);
  return with_error(errcode_ret, CL_SUCCESS, m);
}

cl_int CL_API_CALL get_pipe_info(cl_mem m, cl_pipe_info name, size_t size, void* value,
                                 size_t* size_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(m) || !m->pipe) return CL_INVALID_MEM_OBJECT;
  switch (name) {
    case CL_PIPE_PACKET_SIZE:
      return answer_value<cl_uint>(size, value, size_ret, m->pipe->packet_bytes);
    case CL_PIPE_MAX_PACKETS:
      return answer_value<cl_uint>(size, value, size_ret, m->pipe->max_packets);
    default:
      return CL_INVALID_VALUE;
  }
}

cl_int host_pipe_call(cl_mem m, void* value, bool write) {
  std::lock_guard lock(api_mutex());
  if (!alive(m) || !m->pipe) return CL_INVALID_MEM_OBJECT;
  if (!value) return CL_INVALID_VALUE;
  if (!(m->flags & (write ? CL_MEM_HOST_WRITE_ONLY : CL_MEM_HOST_READ_ONLY)))
    return CL_INVALID_MEM_OBJECT;  // the pipe's flags say the host goes the other way
  if (m->pipe->stream_name.empty()) return CL_INVALID_KERNEL;  // never bound (the SDK's code)
  if (!write && !m->pipe->left.empty()) {
    std::memcpy(value, m->pipe->left.front().data(), m->pipe->packet_bytes);
    m->pipe->left.pop_front();
    return CL_SUCCESS;
  }
  const std::span<std::byte> bytes(static_cast<std::byte*>(value), m->pipe->packet_bytes);
  for (auto& [device, session] : m->context->sessions)
    if (session->uses_host_pipe(m)) {
      m->pipe->unbound_calls = 0;
      return session->host_pipe_call(m, bytes, write);
    }
  // Bound, but to no kernel enqueued so far: the SDK's runtime keeps what fits of the host's
  // writes for the kernel and fails the rest, and every read. A host that keeps trying waits for
  // a kernel it never enqueues.
  if (write && m->pipe->early.size() < m->pipe->max_packets) {
    m->pipe->early.emplace_back(bytes.begin(), bytes.end());
    return CL_SUCCESS;
  }
  if (++m->pipe->unbound_calls >= DeviceSession::stuck_host_pipe_calls) {
    std::fflush(stdout);
    fmt::print(stderr,
               "threefold platform: DEADLOCK: the host {} a host pipe ({}) {} times in a row, and "
               "no kernel enqueued so far is bound to it (clSetKernelArg, then enqueue the "
               "kernel before its host pipe's calls)\n",
               write ? "writes" : "reads", write ? "CL_PIPE_FULL" : "CL_PIPE_EMPTY",
               m->pipe->unbound_calls);
    std::fflush(stderr);
    std::_Exit(4);
  }
  return write ? CL_PIPE_FULL : CL_PIPE_EMPTY;
}

cl_int CL_API_CALL read_pipe_intel_fpga(cl_mem pipe, void* value) {
  return host_pipe_call(pipe, value, false);
}

cl_int CL_API_CALL write_pipe_intel_fpga(cl_mem pipe, const void* value) {
  return host_pipe_call(pipe, const_cast<void*>(value), true);
}

}  // namespace

void* host_pipe_extension_function(const char* name) {
  if (std::strcmp(name, "clReadPipeIntelFPGA") == 0)
    return reinterpret_cast<void*>(&read_pipe_intel_fpga);
  if (std::strcmp(name, "clWritePipeIntelFPGA") == 0)
    return reinterpret_cast<void*>(&write_pipe_intel_fpga);
  return nullptr;
}

std::vector<ApiEntry> extension_entries() {
  std::vector<ApiEntry> entries;
  for (const char* name : {"clReadPipeIntelFPGA", "clWritePipeIntelFPGA", "clMapHostPipeIntelFPGA",
                           "clUnmapHostPipeIntelFPGA"})
    entries.push_back({name, host_pipe_extension_function(name) != nullptr});
  return entries;
}

void install_host_pipe_api(cl_icd_dispatch& t) {
  t.clCreatePipe = create_pipe;
  t.clGetPipeInfo = get_pipe_info;
}

}  // namespace threefold::platform
