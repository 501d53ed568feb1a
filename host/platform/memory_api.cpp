// Buffers: creation with the usual flags, and reads, writes, copies, fills and maps, each a
// command of a queue (timed over PCIe on the model device).
#include <algorithm>
#include <cstring>

#include "platform/api_install.hpp"
#include "platform/enqueue.hpp"
#include "platform/platform_lock.hpp"

namespace threefold::platform {
namespace {

constexpr cl_mem_flags access_flags = CL_MEM_READ_WRITE | CL_MEM_WRITE_ONLY | CL_MEM_READ_ONLY;
constexpr cl_mem_flags host_flags =
    CL_MEM_USE_HOST_PTR | CL_MEM_ALLOC_HOST_PTR | CL_MEM_COPY_HOST_PTR;
constexpr cl_mem_flags host_access_flags =
    CL_MEM_HOST_WRITE_ONLY | CL_MEM_HOST_READ_ONLY | CL_MEM_HOST_NO_ACCESS;

bool more_than_one(cl_mem_flags bits) { return (bits & (bits - 1)) != 0; }

cl_mem CL_API_CALL create_buffer(cl_context c, cl_mem_flags flags, size_t size, void* host_ptr,
                                 cl_int* errcode_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(c)) return with_error<cl_mem>(errcode_ret, CL_INVALID_CONTEXT, nullptr);
  if (flags == 0) flags = CL_MEM_READ_WRITE;
  const cl_mem_flags known = access_flags | host_flags | host_access_flags;
  if ((flags & ~known) || more_than_one(flags & access_flags) ||
      more_than_one(flags & host_access_flags) ||
      ((flags & CL_MEM_USE_HOST_PTR) && (flags & (CL_MEM_ALLOC_HOST_PTR | CL_MEM_COPY_HOST_PTR))))
    return with_error<cl_mem>(errcode_ret, CL_INVALID_VALUE, nullptr);
  if (size == 0 || size > (size_t(1) << 31))
    return with_error<cl_mem>(errcode_ret, CL_INVALID_BUFFER_SIZE, nullptr);
  const bool needs_ptr = flags & (CL_MEM_USE_HOST_PTR | CL_MEM_COPY_HOST_PTR);
  if (needs_ptr != (host_ptr != nullptr))
    return with_error<cl_mem>(errcode_ret, CL_INVALID_HOST_PTR, nullptr);
  auto* m = new _cl_mem();
  m->dispatch = dispatch_table();
  m->context = c;
  m->flags = flags;
  m->size_bytes = size;
  if (flags & CL_MEM_USE_HOST_PTR) {
    m->host_ptr = host_ptr;
    m->storage = static_cast<std::byte*>(host_ptr);
  } else {
    try {
      m->owned.reset(new (std::align_val_t(64)) std::byte[size]());
    } catch (const std::bad_alloc&) {
      delete m;
      return with_error<cl_mem>(errcode_ret, CL_MEM_OBJECT_ALLOCATION_FAILURE, nullptr);
    }
    m->storage = m->owned.get();
    if (flags & CL_MEM_COPY_HOST_PTR) std::memcpy(m->storage, host_ptr, size);
  }
  register_object(m, ObjectKind::mem);
  retain_context(c);
  return with_error(errcode_ret, CL_SUCCESS, m);
}

cl_int CL_API_CALL retain_mem(cl_mem m) {
  std::lock_guard lock(api_mutex());
  if (!alive(m)) return CL_INVALID_MEM_OBJECT;
  ++m->count.references;
  return CL_SUCCESS;
}

cl_int CL_API_CALL release_mem_api(cl_mem m) {
  std::lock_guard lock(api_mutex());
  if (!alive(m)) return CL_INVALID_MEM_OBJECT;
  release_mem(m);
  return CL_SUCCESS;
}

cl_int CL_API_CALL get_mem_info(cl_mem m, cl_mem_info name, size_t size, void* value,
                                size_t* size_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(m)) return CL_INVALID_MEM_OBJECT;
  switch (name) {
    case CL_MEM_TYPE:
      return answer_value<cl_mem_object_type>(size, value, size_ret,
                                              m->pipe ? CL_MEM_OBJECT_PIPE : CL_MEM_OBJECT_BUFFER);
    case CL_MEM_FLAGS:
      return answer_value<cl_mem_flags>(size, value, size_ret, m->flags);
    case CL_MEM_SIZE:
      return answer_value<size_t>(size, value, size_ret, m->size_bytes);
    case CL_MEM_HOST_PTR:
      return answer_value<void*>(size, value, size_ret, m->host_ptr);
    case CL_MEM_MAP_COUNT:
      return answer_value<cl_uint>(size, value, size_ret, m->map_count);
    case CL_MEM_REFERENCE_COUNT:
      return answer_value<cl_uint>(size, value, size_ret, m->count.references);
    case CL_MEM_CONTEXT:
      return answer_value<cl_context>(size, value, size_ret, m->context);
    case CL_MEM_ASSOCIATED_MEMOBJECT:
      return answer_value<cl_mem>(size, value, size_ret, nullptr);
    case CL_MEM_OFFSET:
      return answer_value<size_t>(size, value, size_ret, 0);
    default:
      return CL_INVALID_VALUE;
  }
}

cl_int CL_API_CALL set_destructor_callback(cl_mem m, void(CL_CALLBACK* notify)(cl_mem, void*),
                                           void* user_data) {
  std::lock_guard lock(api_mutex());
  if (!alive(m)) return CL_INVALID_MEM_OBJECT;
  if (!notify) return CL_INVALID_VALUE;
  m->destructor_callbacks.emplace_back(notify, user_data);
  return CL_SUCCESS;
}

// The checks of a transfer between the host and part of a buffer.
cl_int check_region(cl_command_queue q, cl_mem m, size_t offset, size_t bytes) {
  if (!alive(q)) return CL_INVALID_COMMAND_QUEUE;
  if (!alive(m) || m->pipe) return CL_INVALID_MEM_OBJECT;
  if (m->context != q->context) return CL_INVALID_CONTEXT;
  if (offset > m->size_bytes || bytes > m->size_bytes - offset) return CL_INVALID_VALUE;
  return CL_SUCCESS;
}

Command buffer_command(std::initializer_list<cl_mem> mems) {
  Command command;
  for (cl_mem m : mems) {
    hold_mem(m);
    command.retained.push_back(m);
  }
  return command;
}

cl_int CL_API_CALL enqueue_read_buffer(cl_command_queue q, cl_mem m, cl_bool blocking,
                                       size_t offset, size_t bytes, void* ptr, cl_uint num_waits,
                                       const cl_event* waits, cl_event* event) {
  std::lock_guard lock(api_mutex());
  if (cl_int e = check_region(q, m, offset, bytes); e != CL_SUCCESS) return e;
  if (!ptr || bytes == 0) return CL_INVALID_VALUE;
  if (m->flags & (CL_MEM_HOST_WRITE_ONLY | CL_MEM_HOST_NO_ACCESS)) return CL_INVALID_OPERATION;
  if (cl_int e = check_enqueue(q, num_waits, waits); e != CL_SUCCESS) return e;
  Command command = buffer_command({m});
  command.bytes_from_device = bytes;
  command.host_action = [m, offset, bytes, ptr] { std::memcpy(ptr, m->storage + offset, bytes); };
  return enqueue(q, CL_COMMAND_READ_BUFFER, std::move(command), num_waits, waits, event, blocking);
}

cl_int CL_API_CALL enqueue_write_buffer(cl_command_queue q, cl_mem m, cl_bool blocking,
                                        size_t offset, size_t bytes, const void* ptr,
                                        cl_uint num_waits, const cl_event* waits, cl_event* event) {
  std::lock_guard lock(api_mutex());
  if (cl_int e = check_region(q, m, offset, bytes); e != CL_SUCCESS) return e;
  if (!ptr || bytes == 0) return CL_INVALID_VALUE;
  if (m->flags & (CL_MEM_HOST_READ_ONLY | CL_MEM_HOST_NO_ACCESS)) return CL_INVALID_OPERATION;
  if (cl_int e = check_enqueue(q, num_waits, waits); e != CL_SUCCESS) return e;
  Command command = buffer_command({m});
  command.bytes_to_device = bytes;
  if (blocking) {
    command.host_action = [m, offset, bytes, ptr] { std::memcpy(m->storage + offset, ptr, bytes); };
  } else {
    // The host may reuse its memory once the event completes; until then the data is the
    // command's, so it is taken now (a later run of the command copies what was given).
    auto copy = std::make_shared<std::vector<std::byte>>(
        static_cast<const std::byte*>(ptr), static_cast<const std::byte*>(ptr) + bytes);
    command.host_action = [m, offset, copy] {
      std::memcpy(m->storage + offset, copy->data(), copy->size());
    };
  }
  return enqueue(q, CL_COMMAND_WRITE_BUFFER, std::move(command), num_waits, waits, event, blocking);
}

cl_int CL_API_CALL enqueue_copy_buffer(cl_command_queue q, cl_mem from, cl_mem to,
                                       size_t from_offset, size_t to_offset, size_t bytes,
                                       cl_uint num_waits, const cl_event* waits, cl_event* event) {
  std::lock_guard lock(api_mutex());
  if (cl_int e = check_region(q, from, from_offset, bytes); e != CL_SUCCESS) return e;
  if (cl_int e = check_region(q, to, to_offset, bytes); e != CL_SUCCESS) return e;
  if (bytes == 0) return CL_INVALID_VALUE;
  if (from == to && std::max(from_offset, to_offset) < std::min(from_offset, to_offset) + bytes)
    return CL_MEM_COPY_OVERLAP;
  if (cl_int e = check_enqueue(q, num_waits, waits); e != CL_SUCCESS) return e;
  Command command = buffer_command({from, to});
  // On the board a copy stays in its global memory: no PCIe time.
  command.host_action = [=] {
    std::memmove(to->storage + to_offset, from->storage + from_offset, bytes);
  };
  return enqueue(q, CL_COMMAND_COPY_BUFFER, std::move(command), num_waits, waits, event, false);
}

cl_int CL_API_CALL enqueue_fill_buffer(cl_command_queue q, cl_mem m, const void* pattern,
                                       size_t pattern_bytes, size_t offset, size_t bytes,
                                       cl_uint num_waits, const cl_event* waits, cl_event* event) {
  std::lock_guard lock(api_mutex());
  if (cl_int e = check_region(q, m, offset, bytes); e != CL_SUCCESS) return e;
  const bool power_of_two = pattern_bytes && !(pattern_bytes & (pattern_bytes - 1));
  if (!pattern || !power_of_two || pattern_bytes > 128 || offset % pattern_bytes ||
      bytes % pattern_bytes)
    return CL_INVALID_VALUE;
  if (cl_int e = check_enqueue(q, num_waits, waits); e != CL_SUCCESS) return e;
  Command command = buffer_command({m});
  auto value = std::make_shared<std::vector<std::byte>>(
      static_cast<const std::byte*>(pattern),
      static_cast<const std::byte*>(pattern) + pattern_bytes);
  command.host_action = [m, offset, bytes, value] {
    for (size_t at = 0; at < bytes; at += value->size())
      std::memcpy(m->storage + offset + at, value->data(), value->size());
  };
  return enqueue(q, CL_COMMAND_FILL_BUFFER, std::move(command), num_waits, waits, event, false);
}

void* CL_API_CALL enqueue_map_buffer(cl_command_queue q, cl_mem m, cl_bool blocking,
                                     cl_map_flags flags, size_t offset, size_t bytes,
                                     cl_uint num_waits, const cl_event* waits, cl_event* event,
                                     cl_int* errcode_ret) {
  std::lock_guard lock(api_mutex());
  if (cl_int e = check_region(q, m, offset, bytes); e != CL_SUCCESS)
    return with_error<void*>(errcode_ret, e, nullptr);
  const cl_map_flags known = CL_MAP_READ | CL_MAP_WRITE | CL_MAP_WRITE_INVALIDATE_REGION;
  if (bytes == 0 || (flags & ~known) ||
      ((flags & CL_MAP_WRITE_INVALIDATE_REGION) && (flags & (CL_MAP_READ | CL_MAP_WRITE))))
    return with_error<void*>(errcode_ret, CL_INVALID_VALUE, nullptr);
  const bool reads = flags & CL_MAP_READ;
  const bool writes = flags & (CL_MAP_WRITE | CL_MAP_WRITE_INVALIDATE_REGION);
  if ((reads && (m->flags & (CL_MEM_HOST_WRITE_ONLY | CL_MEM_HOST_NO_ACCESS))) ||
      (writes && (m->flags & (CL_MEM_HOST_READ_ONLY | CL_MEM_HOST_NO_ACCESS))))
    return with_error<void*>(errcode_ret, CL_INVALID_OPERATION, nullptr);
  if (cl_int e = check_enqueue(q, num_waits, waits); e != CL_SUCCESS)
    return with_error<void*>(errcode_ret, e, nullptr);
  Command command = buffer_command({m});
  // The buffer lives in host memory: mapping moves nothing here, but on the board a read map
  // brings the region over PCIe (and a write map's unmap takes it back).
  if (flags & CL_MAP_READ) command.bytes_from_device = bytes;
  ++m->map_count;
  m->maps.emplace(m->storage + offset, std::make_pair(bytes, flags));
  const cl_int e =
      enqueue(q, CL_COMMAND_MAP_BUFFER, std::move(command), num_waits, waits, event, blocking);
  if (e != CL_SUCCESS) return with_error<void*>(errcode_ret, e, nullptr);
  return with_error<void*>(errcode_ret, CL_SUCCESS, m->storage + offset);
}

cl_int CL_API_CALL enqueue_unmap(cl_command_queue q, cl_mem m, void* mapped, cl_uint num_waits,
                                 const cl_event* waits, cl_event* event) {
  std::lock_guard lock(api_mutex());
  if (!alive(q)) return CL_INVALID_COMMAND_QUEUE;
  if (!alive(m) || m->pipe) return CL_INVALID_MEM_OBJECT;
  if (m->context != q->context) return CL_INVALID_CONTEXT;
  const auto region = m->maps.find(static_cast<std::byte*>(mapped));
  if (region == m->maps.end()) return CL_INVALID_VALUE;  // not a pointer a map of m returned
  if (cl_int e = check_enqueue(q, num_waits, waits); e != CL_SUCCESS) return e;
  Command command = buffer_command({m});
  const auto [bytes, flags] = region->second;
  if (flags & (CL_MAP_WRITE | CL_MAP_WRITE_INVALIDATE_REGION)) command.bytes_to_device = bytes;
  m->maps.erase(region);
  --m->map_count;
  return enqueue(q, CL_COMMAND_UNMAP_MEM_OBJECT, std::move(command), num_waits, waits, event,
                 false);
}

}  // namespace

void install_memory_api(cl_icd_dispatch& t) {
  t.clCreateBuffer = create_buffer;
  t.clRetainMemObject = retain_mem;
  t.clReleaseMemObject = release_mem_api;
  t.clGetMemObjectInfo = get_mem_info;
  t.clSetMemObjectDestructorCallback = set_destructor_callback;
  t.clEnqueueReadBuffer = enqueue_read_buffer;
  t.clEnqueueWriteBuffer = enqueue_write_buffer;
  t.clEnqueueCopyBuffer = enqueue_copy_buffer;
  t.clEnqueueFillBuffer = enqueue_fill_buffer;
  t.clEnqueueMapBuffer = enqueue_map_buffer;
  t.clEnqueueUnmapMemObject = enqueue_unmap;
}

}  // namespace threefold::platform
