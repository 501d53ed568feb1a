// Contexts and command queues; clFlush and clFinish.
#include <algorithm>
#include <cstdlib>
#include <mutex>

#include "platform/api_install.hpp"
#include "platform/cl_objects.hpp"
#include "platform/enqueue.hpp"
#include "platform/platform_lock.hpp"
#include "platform/platform_settings.hpp"

namespace threefold::platform {
namespace {

// Contexts the host never released get their report at exit.
void report_at_exit() {
  std::lock_guard lock(api_mutex());
  const std::vector<cl_context> contexts = live_contexts();  // a report may release one
  for (cl_context c : contexts)
    for (auto& [device, session] : c->sessions) session->finish_report();
}

cl_int check_properties(const cl_context_properties* properties) {
  for (const cl_context_properties* p = properties; p && *p; p += 2) {
    if (p[0] == CL_CONTEXT_PLATFORM) {
      if (reinterpret_cast<cl_platform_id>(p[1]) != the_platform()) return CL_INVALID_PLATFORM;
    } else if (p[0] != CL_CONTEXT_INTEROP_USER_SYNC) {
      return CL_INVALID_PROPERTY;
    }
  }
  return CL_SUCCESS;
}

cl_context make_context(const cl_context_properties* properties,
                        std::vector<cl_device_id> devices) {
  static std::once_flag at_exit;
  std::call_once(at_exit, [] {
    // What the handler uses must outlive it: statics made before it is registered are
    // destroyed after it runs.
    (void)live_contexts();
    (void)is_object(nullptr, ObjectKind::context);
    (void)settings();
    std::atexit(report_at_exit);
  });
  auto* c = new _cl_context();
  c->dispatch = dispatch_table();
  c->devices = std::move(devices);
  for (const cl_context_properties* p = properties; p && *p; p += 2)
    c->properties.insert(c->properties.end(), {p[0], p[1]});
  if (!c->properties.empty()) c->properties.push_back(0);
  register_object(c, ObjectKind::context);
  live_contexts().push_back(c);
  return c;
}

cl_context CL_API_CALL create_context(const cl_context_properties* properties, cl_uint num_devices,
                                      const cl_device_id* devices,
                                      void(CL_CALLBACK* notify)(const char*, const void*, size_t,
                                                                void*),
                                      void* user_data, cl_int* errcode_ret) {
  std::lock_guard lock(api_mutex());
  if (!devices || num_devices == 0 || (!notify && user_data))
    return with_error<cl_context>(errcode_ret, CL_INVALID_VALUE, nullptr);
  if (cl_int e = check_properties(properties); e != CL_SUCCESS)
    return with_error<cl_context>(errcode_ret, e, nullptr);
  for (cl_uint i = 0; i < num_devices; ++i)
    if (!is_device(devices[i]))
      return with_error<cl_context>(errcode_ret, CL_INVALID_DEVICE, nullptr);
  return with_error(
      errcode_ret, CL_SUCCESS,
      make_context(properties, std::vector<cl_device_id>(devices, devices + num_devices)));
}

cl_context CL_API_CALL create_context_from_type(const cl_context_properties* properties,
                                                cl_device_type type,
                                                void(CL_CALLBACK* notify)(const char*, const void*,
                                                                          size_t, void*),
                                                void* user_data, cl_int* errcode_ret) {
  std::lock_guard lock(api_mutex());
  if (!notify && user_data) return with_error<cl_context>(errcode_ret, CL_INVALID_VALUE, nullptr);
  if (cl_int e = check_properties(properties); e != CL_SUCCESS)
    return with_error<cl_context>(errcode_ret, e, nullptr);
  const cl_device_type known = CL_DEVICE_TYPE_DEFAULT | CL_DEVICE_TYPE_CPU | CL_DEVICE_TYPE_GPU |
                               CL_DEVICE_TYPE_ACCELERATOR | CL_DEVICE_TYPE_CUSTOM;
  if (type == 0 || (type != CL_DEVICE_TYPE_ALL && (type & ~known)))
    return with_error<cl_context>(errcode_ret, CL_INVALID_DEVICE_TYPE, nullptr);
  std::vector<cl_device_id> devices;
  if (type & (CL_DEVICE_TYPE_ACCELERATOR | CL_DEVICE_TYPE_DEFAULT) || type == CL_DEVICE_TYPE_ALL)
    devices = the_devices();
  if (type == CL_DEVICE_TYPE_DEFAULT && devices.size() > 1)
    devices.erase(devices.begin() + 1, devices.end());
  if (devices.empty()) return with_error<cl_context>(errcode_ret, CL_DEVICE_NOT_FOUND, nullptr);
  return with_error(errcode_ret, CL_SUCCESS, make_context(properties, devices));
}

cl_int CL_API_CALL retain_context_api(cl_context c) {
  std::lock_guard lock(api_mutex());
  if (!alive(c)) return CL_INVALID_CONTEXT;
  retain_context(c);
  return CL_SUCCESS;
}

cl_int CL_API_CALL release_context_api(cl_context c) {
  std::lock_guard lock(api_mutex());
  if (!alive(c)) return CL_INVALID_CONTEXT;
  release_context(c);
  if (!c->count.alive) std::erase(live_contexts(), c);
  return CL_SUCCESS;
}

cl_int CL_API_CALL get_context_info(cl_context c, cl_context_info name, size_t size, void* value,
                                    size_t* size_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(c)) return CL_INVALID_CONTEXT;
  switch (name) {
    case CL_CONTEXT_REFERENCE_COUNT:
      return answer_value<cl_uint>(size, value, size_ret, c->count.references);
    case CL_CONTEXT_NUM_DEVICES:
      return answer_value<cl_uint>(size, value, size_ret, cl_uint(c->devices.size()));
    case CL_CONTEXT_DEVICES:
      return answer(size, value, size_ret, c->devices.data(),
                    c->devices.size() * sizeof(cl_device_id));
    case CL_CONTEXT_PROPERTIES:
      return answer(size, value, size_ret, c->properties.data(),
                    c->properties.size() * sizeof(cl_context_properties));
    default:
      return CL_INVALID_VALUE;
  }
}

cl_command_queue make_queue(cl_context c, cl_device_id device, cl_command_queue_properties props,
                            cl_int* errcode_ret) {
  if (!alive(c)) return with_error<cl_command_queue>(errcode_ret, CL_INVALID_CONTEXT, nullptr);
  if (std::find(c->devices.begin(), c->devices.end(), device) == c->devices.end())
    return with_error<cl_command_queue>(errcode_ret, CL_INVALID_DEVICE, nullptr);
  if (props & ~cl_command_queue_properties(CL_QUEUE_PROFILING_ENABLE |
                                           CL_QUEUE_OUT_OF_ORDER_EXEC_MODE_ENABLE))
    return with_error<cl_command_queue>(errcode_ret, CL_INVALID_QUEUE_PROPERTIES, nullptr);
  static int next_index = 0;
  auto* q = new _cl_command_queue();
  q->dispatch = dispatch_table();
  q->context = c;
  q->device = device;
  q->properties = props;
  q->queue_index = next_index++;
  register_object(q, ObjectKind::queue);
  retain_context(c);
  return with_error(errcode_ret, CL_SUCCESS, q);
}

cl_command_queue CL_API_CALL create_command_queue(cl_context c, cl_device_id device,
                                                  cl_command_queue_properties props,
                                                  cl_int* errcode_ret) {
  std::lock_guard lock(api_mutex());
  return make_queue(c, device, props, errcode_ret);
}

cl_command_queue CL_API_CALL create_command_queue_with_properties(
    cl_context c, cl_device_id device, const cl_queue_properties* properties, cl_int* errcode_ret) {
  std::lock_guard lock(api_mutex());
  cl_command_queue_properties props = 0;
  for (const cl_queue_properties* p = properties; p && *p; p += 2) {
    if (p[0] == CL_QUEUE_PROPERTIES)
      props = cl_command_queue_properties(p[1]);
    else
      return with_error<cl_command_queue>(errcode_ret, CL_INVALID_VALUE, nullptr);
  }
  return make_queue(c, device, props, errcode_ret);
}

cl_int CL_API_CALL retain_queue(cl_command_queue q) {
  std::lock_guard lock(api_mutex());
  if (!alive(q)) return CL_INVALID_COMMAND_QUEUE;
  ++q->count.references;
  return CL_SUCCESS;
}

cl_int CL_API_CALL release_queue(cl_command_queue q) {
  std::lock_guard lock(api_mutex());
  if (!alive(q)) return CL_INVALID_COMMAND_QUEUE;
  if (--q->count.references > 0) return CL_SUCCESS;
  // Releasing a queue flushes it; its commands still run (OpenCL 1.2, 5.1).
  q->count.alive = false;
  release_context(q->context);
  if (!q->context->count.alive) std::erase(live_contexts(), q->context);
  return CL_SUCCESS;
}

cl_int CL_API_CALL get_queue_info(cl_command_queue q, cl_command_queue_info name, size_t size,
                                  void* value, size_t* size_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(q)) return CL_INVALID_COMMAND_QUEUE;
  switch (name) {
    case CL_QUEUE_CONTEXT:
      return answer_value<cl_context>(size, value, size_ret, q->context);
    case CL_QUEUE_DEVICE:
      return answer_value<cl_device_id>(size, value, size_ret, q->device);
    case CL_QUEUE_REFERENCE_COUNT:
      return answer_value<cl_uint>(size, value, size_ret, q->count.references);
    case CL_QUEUE_PROPERTIES:
      return answer_value<cl_command_queue_properties>(size, value, size_ret, q->properties);
    default:
      return CL_INVALID_VALUE;
  }
}

cl_int CL_API_CALL flush(cl_command_queue q) {
  std::lock_guard lock(api_mutex());
  // Commands start when the host needs their results (device_session.hpp): a flush only promises
  // that they will.
  return alive(q) ? CL_SUCCESS : CL_INVALID_COMMAND_QUEUE;
}

cl_int CL_API_CALL finish(cl_command_queue q) {
  std::lock_guard lock(api_mutex());
  if (!alive(q)) return CL_INVALID_COMMAND_QUEUE;
  wait_for_queue(q);
  return CL_SUCCESS;
}

}  // namespace

void install_context_api(cl_icd_dispatch& t) {
  t.clCreateContext = create_context;
  t.clCreateContextFromType = create_context_from_type;
  t.clRetainContext = retain_context_api;
  t.clReleaseContext = release_context_api;
  t.clGetContextInfo = get_context_info;
  t.clCreateCommandQueue = create_command_queue;
  t.clCreateCommandQueueWithProperties = create_command_queue_with_properties;
  t.clRetainCommandQueue = retain_queue;
  t.clReleaseCommandQueue = release_queue;
  t.clGetCommandQueueInfo = get_queue_info;
  t.clFlush = flush;
  t.clFinish = finish;
}

}  // namespace threefold::platform
