// Kernel launches, markers and barriers, and events: what a host program waits on and times.
#include <fmt/format.h>

#include <algorithm>
#include <functional>

#include "platform/api_install.hpp"
#include "platform/enqueue.hpp"
#include "platform/platform_lock.hpp"

namespace threefold::platform {

cl_int check_enqueue(cl_command_queue q, cl_uint num_waits, const cl_event* waits) {
  if (!alive(q)) return CL_INVALID_COMMAND_QUEUE;
  if ((num_waits > 0) != (waits != nullptr)) return CL_INVALID_EVENT_WAIT_LIST;
  for (cl_uint i = 0; i < num_waits; ++i) {
    if (!alive(waits[i])) return CL_INVALID_EVENT_WAIT_LIST;
    if (waits[i]->context != q->context) return CL_INVALID_CONTEXT;
  }
  return CL_SUCCESS;
}

namespace {

cl_event make_event(cl_context c, cl_command_queue q, cl_command_type type) {
  auto* e = new _cl_event();
  e->dispatch = dispatch_table();
  e->context = c;
  e->queue = q;
  e->type = type;
  register_object(e, ObjectKind::event);
  retain_context(c);
  return e;
}

}  // namespace

cl_int enqueue(cl_command_queue q, cl_command_type type, Command command, cl_uint num_waits,
               const cl_event* waits, cl_event* event_out, bool blocking) {
  cl_event event = make_event(q->context, q, type);
  command.event = event;  // the command's reference
  if (event_out) {
    ++event->count.references;
    *event_out = event;
  }
  for (cl_uint i = 0; i < num_waits; ++i) {
    ++waits[i]->count.references;
    command.waits.push_back(waits[i]);
  }
  // Only events not yet complete are worth remembering for clFinish and barriers.
  if (q->issued.size() > 64)
    std::erase_if(q->issued, [](cl_event e) { return e->status == CL_COMPLETE; });
  if (q->out_of_order()) {
    // A barrier waits for every earlier command of the queue, and every later one for it.
    if (command.waits_for_earlier)
      for (cl_event e : q->issued)
        if (e->status != CL_COMPLETE) {
          ++e->count.references;
          command.waits.push_back(e);
        }
    if (q->last_barrier && q->last_barrier->status != CL_COMPLETE) {
      ++q->last_barrier->count.references;
      command.waits.push_back(q->last_barrier);
    }
    if (command.holds_later) {
      if (q->last_barrier) release_event(q->last_barrier);
      ++event->count.references;  // the queue's, until the next barrier
      q->last_barrier = event;
    }
  }
  q->issued.push_back(event);
  ++event->count.references;  // kept for the queue's issued list until the event is done with
  DeviceSession& session = q->context->session(q->device);
  session.submit(q->out_of_order() ? session.new_queue() : q->queue_index, std::move(command));
  if (blocking) wait_for_event(event);
  release_event(event);
  return CL_SUCCESS;
}

namespace {

// Steps every device of the context (a wait list may hold another device's events) until `done`;
// with nothing left that can run, a deadlock (`must`) or false.
bool run_context_until(cl_context c, cl_device_id device, const std::function<bool()>& done,
                       bool must) {
  DeviceSession& awaited = c->session(device);
  while (!done()) {
    bool progress = false;
    for (auto& [d, session] : c->sessions) progress = session->step() || progress;
    if (progress) continue;
    if (!must) return false;
    awaited.end_program("DEADLOCK",
                        "the host waits for commands that wait for events that never complete "
                        "(a user event never set, or wait lists that close a cycle)\n",
                        4);
  }
  return true;
}

bool ended(cl_event e) { return e->status == CL_COMPLETE || e->status < 0; }

}  // namespace

void wait_for_queue(cl_command_queue q) {
  run_context_until(
      q->context, q->device, [q] { return std::all_of(q->issued.begin(), q->issued.end(), ended); },
      true);
}

bool wait_for_event(cl_event e, bool must) {
  if (ended(e) || !e->queue) return e->status == CL_COMPLETE;
  return run_context_until(
             e->queue->context, e->queue->device, [e] { return ended(e); }, must) &&
         e->status == CL_COMPLETE;
}

namespace {

cl_int enqueue_launch(cl_command_queue q, cl_kernel k, cl_uint dims, const size_t* offset,
                      const size_t* global, const size_t* local, bool task, cl_uint num_waits,
                      const cl_event* waits, cl_event* event) {
  if (!alive(q)) return CL_INVALID_COMMAND_QUEUE;
  if (!alive(k)) return CL_INVALID_KERNEL;
  if (k->program->context != q->context) return CL_INVALID_CONTEXT;
  const auto& devices = k->program->devices;
  if (std::find(devices.begin(), devices.end(), q->device) == devices.end())
    return CL_INVALID_PROGRAM_EXECUTABLE;  // not built for the queue's device
  const model::KernelInfo& info = *k->info;
  KernelLaunch launch;
  launch.kernel = info.name;
  if (!task) {
    if (dims < 1 || dims > 3) return CL_INVALID_WORK_DIMENSION;
    if (!global) return CL_INVALID_GLOBAL_WORK_SIZE;
    runtime::NdRange range;
    range.dimensions = dims;
    uint64_t items = 1;
    for (cl_uint d = 0; d < dims; ++d) {
      if (global[d] == 0) return CL_INVALID_GLOBAL_WORK_SIZE;
      range.global_size[d] = global[d];
      range.global_offset[d] = offset ? offset[d] : 0;
      if (local) {
        if (local[d] == 0 || global[d] % local[d]) return CL_INVALID_WORK_GROUP_SIZE;
        range.local_size[d] = local[d];
      } else if (info.reqd_work_group_size && !info.single_work_item()) {
        // OpenCL 1.2 (clEnqueueNDRangeKernel): no local size for a kernel that requires one.
        return CL_INVALID_WORK_GROUP_SIZE;
      } else {
        range.local_size[d] = runtime::default_local_size(global[d]);
      }
      items *= global[d];
    }
    if (info.reqd_work_group_size)
      for (cl_uint d = 0; d < 3; ++d)
        if (range.local_size[d] !=
            (d < info.reqd_work_group_size->size() ? (*info.reqd_work_group_size)[d] : 1))
          return CL_INVALID_WORK_GROUP_SIZE;
    if (info.max_work_group_size && range.work_group_items() > *info.max_work_group_size)
      return CL_INVALID_WORK_GROUP_SIZE;
    // A single-work-item kernel runs as one work-item whichever call enqueues it.
    if (info.single_work_item()) {
      if (items != 1) return CL_INVALID_GLOBAL_WORK_SIZE;
    } else {
      launch.range = range;
    }
  } else if (!info.single_work_item()) {
    launch.range = runtime::NdRange{};  // clEnqueueTask: an NDRange of one work-item
  }
  for (size_t i = 0; i < k->args.size(); ++i) {
    if (!k->args[i].set) return CL_INVALID_KERNEL_ARGS;
    if (k->args[i].mem && !alive(k->args[i].mem)) return CL_INVALID_MEM_OBJECT;
  }
  if (cl_int e = check_enqueue(q, num_waits, waits); e != CL_SUCCESS) return e;
  Command command;
  for (const _cl_kernel::Arg& arg : k->args) {
    launch.args.push_back(arg.arg);
    if (arg.mem) {
      hold_mem(arg.mem);
      command.retained.push_back(arg.mem);
      if (arg.arg.kind == KernelArg::Kind::host_pipe) command.host_pipes[arg.mem] = arg.arg.name;
    }
  }
  command.program = k->program->built;
  command.launch = std::move(launch);
  return enqueue(q, task ? CL_COMMAND_TASK : CL_COMMAND_NDRANGE_KERNEL, std::move(command),
                 num_waits, waits, event, false);
}

cl_int CL_API_CALL enqueue_ndrange(cl_command_queue q, cl_kernel k, cl_uint dims,
                                   const size_t* offset, const size_t* global, const size_t* local,
                                   cl_uint num_waits, const cl_event* waits, cl_event* event) {
  std::lock_guard lock(api_mutex());
  return enqueue_launch(q, k, dims, offset, global, local, false, num_waits, waits, event);
}

cl_int CL_API_CALL enqueue_task(cl_command_queue q, cl_kernel k, cl_uint num_waits,
                                const cl_event* waits, cl_event* event) {
  std::lock_guard lock(api_mutex());
  return enqueue_launch(q, k, 0, nullptr, nullptr, nullptr, true, num_waits, waits, event);
}

// A marker or barrier without a wait list waits for every earlier command of its queue; a
// barrier (or clEnqueueWaitForEvents) holds every later one.
cl_int enqueue_mark(cl_command_queue q, cl_command_type type, bool holds_later, cl_uint num_waits,
                    const cl_event* waits, cl_event* event) {
  if (cl_int e = check_enqueue(q, num_waits, waits); e != CL_SUCCESS) return e;
  Command command;
  command.barrier = true;
  command.waits_for_earlier = num_waits == 0;
  command.holds_later = holds_later;
  return enqueue(q, type, std::move(command), num_waits, waits, event, false);
}

cl_int CL_API_CALL enqueue_marker_with_wait_list(cl_command_queue q, cl_uint num_waits,
                                                 const cl_event* waits, cl_event* event) {
  std::lock_guard lock(api_mutex());
  return enqueue_mark(q, CL_COMMAND_MARKER, false, num_waits, waits, event);
}

cl_int CL_API_CALL enqueue_barrier_with_wait_list(cl_command_queue q, cl_uint num_waits,
                                                  const cl_event* waits, cl_event* event) {
  std::lock_guard lock(api_mutex());
  return enqueue_mark(q, CL_COMMAND_BARRIER, true, num_waits, waits, event);
}

cl_int CL_API_CALL enqueue_marker(cl_command_queue q, cl_event* event) {
  std::lock_guard lock(api_mutex());
  if (!event) return CL_INVALID_VALUE;
  return enqueue_mark(q, CL_COMMAND_MARKER, false, 0, nullptr, event);
}

cl_int CL_API_CALL enqueue_barrier(cl_command_queue q) {
  std::lock_guard lock(api_mutex());
  return enqueue_mark(q, CL_COMMAND_BARRIER, true, 0, nullptr, nullptr);
}

cl_int CL_API_CALL enqueue_wait_for_events(cl_command_queue q, cl_uint num_events,
                                           const cl_event* events) {
  std::lock_guard lock(api_mutex());
  if (num_events == 0 || !events) return CL_INVALID_VALUE;
  for (cl_uint i = 0; i < num_events; ++i)
    if (!alive(events[i])) return CL_INVALID_EVENT;
  // Every later command of the queue waits for these events: a barrier on them.
  return enqueue_mark(q, CL_COMMAND_BARRIER, true, num_events, events, nullptr);
}

cl_int CL_API_CALL wait_for_events(cl_uint num_events, const cl_event* events) {
  std::lock_guard lock(api_mutex());
  if (num_events == 0 || !events) return CL_INVALID_VALUE;
  for (cl_uint i = 0; i < num_events; ++i) {
    if (!alive(events[i])) return CL_INVALID_EVENT;
    if (events[i]->context != events[0]->context) return CL_INVALID_CONTEXT;
  }
  for (cl_uint i = 0; i < num_events; ++i) {
    if (!events[i]->queue && events[i]->status > CL_COMPLETE) {
      // A user event completes only when the host sets it; waiting for it here never ends.
      std::fflush(stdout);
      fmt::print(stderr,
                 "threefold platform: DEADLOCK: clWaitForEvents waits for a user event the host "
                 "has not set, and nothing else can set it\n");
      std::fflush(stderr);
      std::_Exit(4);
    }
    wait_for_event(events[i]);
  }
  for (cl_uint i = 0; i < num_events; ++i)
    if (events[i]->status < 0) return CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST;
  return CL_SUCCESS;
}

cl_int CL_API_CALL get_event_info(cl_event e, cl_event_info name, size_t size, void* value,
                                  size_t* size_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(e)) return CL_INVALID_EVENT;
  switch (name) {
    case CL_EVENT_COMMAND_QUEUE:
      return answer_value<cl_command_queue>(size, value, size_ret, e->queue);
    case CL_EVENT_CONTEXT:
      return answer_value<cl_context>(size, value, size_ret, e->context);
    case CL_EVENT_COMMAND_TYPE:
      return answer_value<cl_command_type>(size, value, size_ret, e->type);
    case CL_EVENT_REFERENCE_COUNT:
      return answer_value<cl_uint>(size, value, size_ret, e->count.references);
    case CL_EVENT_COMMAND_EXECUTION_STATUS:
      // A host that polls the status waits for the command: it runs now (see device_session.hpp).
      wait_for_event(e, false);
      return answer_value<cl_int>(size, value, size_ret, e->status);
    default:
      return CL_INVALID_VALUE;
  }
}

cl_int CL_API_CALL get_event_profiling_info(cl_event e, cl_profiling_info name, size_t size,
                                            void* value, size_t* size_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(e)) return CL_INVALID_EVENT;
  if (!e->queue || !e->queue->profiling() || e->status != CL_COMPLETE)
    return CL_PROFILING_INFO_NOT_AVAILABLE;
  switch (name) {
    case CL_PROFILING_COMMAND_QUEUED:
      return answer_value<cl_ulong>(size, value, size_ret, e->queued_ns);
    case CL_PROFILING_COMMAND_SUBMIT:
      return answer_value<cl_ulong>(size, value, size_ret, e->submit_ns);
    case CL_PROFILING_COMMAND_START:
      return answer_value<cl_ulong>(size, value, size_ret, e->start_ns);
    case CL_PROFILING_COMMAND_END:
    case CL_PROFILING_COMMAND_COMPLETE:
      return answer_value<cl_ulong>(size, value, size_ret, e->end_ns);
    default:
      return CL_INVALID_VALUE;
  }
}

cl_int CL_API_CALL retain_event(cl_event e) {
  std::lock_guard lock(api_mutex());
  if (!alive(e)) return CL_INVALID_EVENT;
  ++e->count.references;
  return CL_SUCCESS;
}

cl_int CL_API_CALL release_event_api(cl_event e) {
  std::lock_guard lock(api_mutex());
  if (!alive(e)) return CL_INVALID_EVENT;
  release_event(e);
  return CL_SUCCESS;
}

cl_int CL_API_CALL set_event_callback(cl_event e, cl_int on_status,
                                      void(CL_CALLBACK* notify)(cl_event, cl_int, void*),
                                      void* user_data) {
  std::lock_guard lock(api_mutex());
  if (!alive(e)) return CL_INVALID_EVENT;
  if (!notify || (on_status != CL_COMPLETE && on_status != CL_RUNNING && on_status != CL_SUBMITTED))
    return CL_INVALID_VALUE;
  // Commands run when the host waits, and every status is passed then: every callback is
  // called on completion (or now, when the event already has its status).
  if (e->status < 0)
    notify(e, e->status, user_data);
  else if (e->status <= on_status)  // CL_COMPLETE 0 < CL_RUNNING 1 < CL_SUBMITTED 2
    notify(e, on_status, user_data);
  else
    e->callbacks.push_back({on_status, notify, user_data});
  return CL_SUCCESS;
}

cl_event CL_API_CALL create_user_event(cl_context c, cl_int* errcode_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(c)) return with_error<cl_event>(errcode_ret, CL_INVALID_CONTEXT, nullptr);
  cl_event e = make_event(c, nullptr, CL_COMMAND_USER);
  e->status = CL_SUBMITTED;
  return with_error(errcode_ret, CL_SUCCESS, e);
}

cl_int CL_API_CALL set_user_event_status(cl_event e, cl_int status) {
  std::lock_guard lock(api_mutex());
  if (!alive(e) || e->queue) return CL_INVALID_EVENT;
  if (status > 0 && status != CL_COMPLETE) return CL_INVALID_VALUE;
  if (e->status == CL_COMPLETE || e->status < 0) return CL_INVALID_OPERATION;
  e->status = status;
  std::vector<_cl_event::Callback> callbacks;
  callbacks.swap(e->callbacks);
  for (const auto& c : callbacks) c.notify(e, status < 0 ? status : c.on_status, c.user_data);
  return CL_SUCCESS;
}

}  // namespace

void install_enqueue_api(cl_icd_dispatch& t) {
  t.clEnqueueNDRangeKernel = enqueue_ndrange;
  t.clEnqueueTask = enqueue_task;
  t.clEnqueueMarker = enqueue_marker;
  t.clEnqueueMarkerWithWaitList = enqueue_marker_with_wait_list;
  t.clEnqueueBarrier = enqueue_barrier;
  t.clEnqueueBarrierWithWaitList = enqueue_barrier_with_wait_list;
  t.clEnqueueWaitForEvents = enqueue_wait_for_events;
  t.clWaitForEvents = wait_for_events;
  t.clGetEventInfo = get_event_info;
  t.clGetEventProfilingInfo = get_event_profiling_info;
  t.clRetainEvent = retain_event;
  t.clReleaseEvent = release_event_api;
  t.clSetEventCallback = set_event_callback;
  t.clCreateUserEvent = create_user_event;
  t.clSetUserEventStatus = set_user_event_status;
}

}  // namespace threefold::platform
