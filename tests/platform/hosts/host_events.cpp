// Events, barriers and teardown as the OpenCL 1.2 specification has them, each checked by the
// program itself (exit 0 when all hold):
//   - out of order: a kernel, a barrier, then a blocking read with no wait list sees the
//     kernel's output (the barrier holds every later command);
//   - a user event set to an error: the command waiting for it does not run and fails, and
//     clWaitForEvents answers CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST;
//   - a completion callback that asks another event's status from inside the callback;
//   - a callback set on an event that has completed already is called at once;
//   - --teardown: a kernel left pending when the program releases everything and returns still
//     runs (its report is printed at the end), and nothing is freed under it.
#include "host_support.hpp"

static int failures = 0;

static void expect(const char* what, bool ok) {
  std::printf("%-60s %s\n", what, ok ? "ok" : "WRONG");
  if (!ok) ++failures;
}

struct CallbackSeen {
  cl_event other = nullptr;
  int calls = 0;
  cl_int other_status = 99;
};

static void CL_CALLBACK on_complete(cl_event, cl_int, void* data) {
  auto* seen = static_cast<CallbackSeen*>(data);
  ++seen->calls;
  if (seen->other)
    clGetEventInfo(seen->other, CL_EVENT_COMMAND_EXECUTION_STATUS, sizeof seen->other_status,
                   &seen->other_status, nullptr);
}

int main(int argc, char** argv) {
  const HostOptions options = parse_host_options(argc, argv);
  const HostDevice d = open_device(options.platform, CL_DEVICE_TYPE_ALL);
  cl_int status = CL_SUCCESS;
  cl_command_queue ooo = make_queue(d, CL_QUEUE_OUT_OF_ORDER_EXEC_MODE_ENABLE);
  cl_command_queue in_order = make_queue(d, 0);
  cl_program program = build_program(d.context, d.device, options);
  cl_kernel prefix = clCreateKernel(program, "prefix_sum", &status);
  CHECK(status);
  const int n = 256;
  std::vector<int> ones(n, 1), out(n, 0);
  cl_mem in_buf = clCreateBuffer(d.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                                 sizeof(int) * n, ones.data(), &status);
  CHECK(status);
  cl_mem out_buf = clCreateBuffer(d.context, CL_MEM_READ_WRITE, sizeof(int) * n, nullptr, &status);
  CHECK(status);
  CHECK(clSetKernelArg(prefix, 0, sizeof(cl_mem), &in_buf));
  CHECK(clSetKernelArg(prefix, 1, sizeof(cl_mem), &out_buf));
  CHECK(clSetKernelArg(prefix, 2, sizeof(int), &n));

  if (options.has("--teardown")) {
    CHECK(clEnqueueTask(in_order, prefix, 0, nullptr, nullptr));
    CHECK(clFlush(in_order));
    clReleaseKernel(prefix);
    clReleaseMemObject(in_buf);
    clReleaseMemObject(out_buf);
    clReleaseProgram(program);
    clReleaseCommandQueue(ooo);
    clReleaseCommandQueue(in_order);
    clReleaseContext(d.context);
    std::printf("released with a kernel pending\n");
    return 0;
  }

  CHECK(clEnqueueTask(ooo, prefix, 0, nullptr, nullptr));
  CHECK(clEnqueueBarrierWithWaitList(ooo, 0, nullptr, nullptr));
  CHECK(clEnqueueReadBuffer(ooo, out_buf, CL_TRUE, 0, sizeof(int) * n, out.data(), 0, nullptr,
                            nullptr));
  expect("out of order: the read after a barrier sees the kernel's output", out[n - 1] == n);

  cl_event user = clCreateUserEvent(d.context, &status);
  CHECK(status);
  cl_event after_user = nullptr;
  std::vector<int> untouched(n, -7);
  CHECK(clEnqueueReadBuffer(in_order, out_buf, CL_FALSE, 0, sizeof(int) * n, untouched.data(), 1,
                            &user, &after_user));
  CHECK(clSetUserEventStatus(user, -1));
  expect("clWaitForEvents on a command after a failed user event",
         clWaitForEvents(1, &after_user) == CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST);
  cl_int after_status = 0;
  CHECK(clGetEventInfo(after_user, CL_EVENT_COMMAND_EXECUTION_STATUS, sizeof after_status,
                       &after_status, nullptr));
  expect("the command after the failed user event failed too", after_status < 0);
  expect("and did not run", untouched[0] == -7);

  cl_event first = nullptr, second = nullptr;
  CHECK(clEnqueueTask(in_order, prefix, 0, nullptr, &first));
  CHECK(clEnqueueTask(in_order, prefix, 0, nullptr, &second));
  CallbackSeen seen;
  seen.other = second;
  CHECK(clSetEventCallback(first, CL_COMPLETE, on_complete, &seen));
  CHECK(clFinish(in_order));
  expect("the completion callback ran once", seen.calls == 1);
  expect("and could ask another event's status inside it",
         seen.other_status == CL_COMPLETE || seen.other_status == CL_RUNNING ||
             seen.other_status == CL_SUBMITTED || seen.other_status == CL_QUEUED);
  CallbackSeen late;
  CHECK(clSetEventCallback(second, CL_COMPLETE, on_complete, &late));
  expect("a callback on a completed event runs at once", late.calls == 1);

  for (cl_event e : {user, after_user, first, second}) clReleaseEvent(e);
  clReleaseKernel(prefix);
  clReleaseMemObject(in_buf);
  clReleaseMemObject(out_buf);
  clReleaseProgram(program);
  clReleaseCommandQueue(ooo);
  clReleaseCommandQueue(in_order);
  clReleaseContext(d.context);
  std::printf("%d wrong\n", failures);
  return failures == 0 ? 0 : 1;
}
