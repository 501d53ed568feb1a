// A host program as the SDK's examples are written: finds the platform, loads the kernels,
// moves buffers, launches an NDRange kernel, a task and a local-memory reduction on an in-order
// and an out-of-order queue, times them with events, and prints what the kernels computed.
#include "host_support.hpp"

int main(int argc, char** argv) {
  const HostOptions options = parse_host_options(argc, argv);
  const HostDevice d = open_device(options.platform, CL_DEVICE_TYPE_ALL);
  cl_device_id device = d.device;
  cl_context context = d.context;
  cl_int status = CL_SUCCESS;
  cl_command_queue queue = make_queue(d, CL_QUEUE_PROFILING_ENABLE);
  cl_command_queue side =
      make_queue(d, CL_QUEUE_PROFILING_ENABLE | CL_QUEUE_OUT_OF_ORDER_EXEC_MODE_ENABLE);
  cl_program program = build_program(context, device, options);
  cl_kernel scale_add = clCreateKernel(program, "scale_add", &status);
  CHECK(status);
  cl_kernel prefix_sum = clCreateKernel(program, "prefix_sum", &status);
  CHECK(status);
  cl_kernel block_sum = clCreateKernel(program, "block_sum", &status);
  CHECK(status);

  // --size N: the work-items (a multiple of 64; default 4096).
  int n = 4096;
  for (size_t i = 0; i + 1 < options.flags.size(); ++i)
    if (options.flags[i] == "--size") n = std::atoi(options.flags[i + 1].c_str());
  if (n <= 0 || n % 64) {
    std::fprintf(stderr, "--size: a positive multiple of 64\n");
    return 2;
  }
  std::vector<int> a(n), b(n);
  for (int i = 0; i < n; ++i) {
    a[i] = (i * 37) % 101 - 50;
    b[i] = (i * 13) % 17;
  }
  const size_t bytes = sizeof(int) * n;
  cl_mem a_buf =
      clCreateBuffer(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, bytes, a.data(), &status);
  CHECK(status);
  cl_mem b_buf = clCreateBuffer(context, CL_MEM_READ_ONLY, bytes, nullptr, &status);
  CHECK(status);
  cl_mem out_buf = clCreateBuffer(context, CL_MEM_READ_WRITE, bytes, nullptr, &status);
  CHECK(status);
  cl_mem prefix_buf = clCreateBuffer(context, CL_MEM_WRITE_ONLY, bytes, nullptr, &status);
  CHECK(status);
  cl_mem sums_buf =
      clCreateBuffer(context, CL_MEM_READ_WRITE, sizeof(int) * (n / 32), nullptr, &status);
  CHECK(status);
  cl_mem copy_buf = clCreateBuffer(context, CL_MEM_READ_WRITE, bytes, nullptr, &status);
  CHECK(status);

  cl_event write_done = nullptr, scale_done = nullptr, prefix_done = nullptr, block_done = nullptr;
  CHECK(clEnqueueWriteBuffer(queue, b_buf, CL_FALSE, 0, bytes, b.data(), 0, nullptr, &write_done));
  const int factor = 3;
  CHECK(clSetKernelArg(scale_add, 0, sizeof(cl_mem), &a_buf));
  CHECK(clSetKernelArg(scale_add, 1, sizeof(cl_mem), &b_buf));
  CHECK(clSetKernelArg(scale_add, 2, sizeof(cl_mem), &out_buf));
  CHECK(clSetKernelArg(scale_add, 3, sizeof(int), &factor));
  const size_t global = n, scale_local = 64;  // its reqd_work_group_size
  CHECK(clEnqueueNDRangeKernel(queue, scale_add, 1, nullptr, &global, &scale_local, 0, nullptr,
                               &scale_done));
  CHECK(clSetKernelArg(prefix_sum, 0, sizeof(cl_mem), &out_buf));
  CHECK(clSetKernelArg(prefix_sum, 1, sizeof(cl_mem), &prefix_buf));
  CHECK(clSetKernelArg(prefix_sum, 2, sizeof(int), &n));
  CHECK(clEnqueueTask(queue, prefix_sum, 0, nullptr, &prefix_done));
  // The reduction on the out-of-order queue, after the scaled values exist.
  CHECK(clSetKernelArg(block_sum, 0, sizeof(cl_mem), &out_buf));
  CHECK(clSetKernelArg(block_sum, 1, sizeof(cl_mem), &sums_buf));
  CHECK(clSetKernelArg(block_sum, 2, sizeof(int) * 32, nullptr));
  const size_t local = 32;
  CHECK(clEnqueueNDRangeKernel(side, block_sum, 1, nullptr, &global, &local, 1, &scale_done,
                               &block_done));
  const int pattern = 7;
  CHECK(
      clEnqueueFillBuffer(side, copy_buf, &pattern, sizeof pattern, 0, bytes, 0, nullptr, nullptr));
  CHECK(clEnqueueBarrierWithWaitList(side, 0, nullptr, nullptr));
  CHECK(clEnqueueCopyBuffer(side, out_buf, copy_buf, 0, 0, bytes / 2, 1, &block_done, nullptr));
  CHECK(clFlush(queue));
  CHECK(clFlush(side));

  std::vector<int> out(n), prefix(n), copy(n);
  CHECK(clEnqueueReadBuffer(queue, out_buf, CL_TRUE, 0, bytes, out.data(), 0, nullptr, nullptr));
  CHECK(clEnqueueReadBuffer(queue, prefix_buf, CL_TRUE, 0, bytes, prefix.data(), 1, &prefix_done,
                            nullptr));
  CHECK(clFinish(side));
  CHECK(clEnqueueReadBuffer(side, copy_buf, CL_TRUE, 0, bytes, copy.data(), 0, nullptr, nullptr));
  int* sums =
      static_cast<int*>(clEnqueueMapBuffer(queue, sums_buf, CL_TRUE, CL_MAP_READ, 0,
                                           sizeof(int) * (n / 32), 0, nullptr, nullptr, &status));
  CHECK(status);
  long long total = 0;
  for (int g = 0; g < n / 32; ++g) total += sums[g];
  std::printf("block sums  hash %016llx total %lld\n", fnv1a(sums, sizeof(int) * (n / 32)), total);
  CHECK(clEnqueueUnmapMemObject(queue, sums_buf, sums, 0, nullptr, nullptr));
  CHECK(clFinish(queue));

  int wrong = 0;
  for (int i = 0; i < n; ++i) wrong += out[i] != a[i] * factor + b[i];
  std::printf("scale_add   hash %016llx out[100] %d wrong %d\n", fnv1a(out.data(), bytes), out[100],
              wrong);
  std::printf("prefix_sum  hash %016llx last %d\n", fnv1a(prefix.data(), bytes), prefix[n - 1]);
  std::printf("fill+copy   hash %016llx copy[0] %d copy[%d] %d\n", fnv1a(copy.data(), bytes),
              copy[0], n - 1, copy[n - 1]);
  cl_int write_status = 0;
  CHECK(clGetEventInfo(write_done, CL_EVENT_COMMAND_EXECUTION_STATUS, sizeof write_status,
                       &write_status, nullptr));
  std::printf("write event %s\n", write_status == CL_COMPLETE ? "complete" : "NOT complete");
  if (options.timing) {
    std::printf("time scale_add_us %.3f\n", elapsed_us(scale_done));
    std::printf("time prefix_sum_us %.3f\n", elapsed_us(prefix_done));
    std::printf("time block_sum_us %.3f\n", elapsed_us(block_done));
    std::printf("time write_us %.3f\n", elapsed_us(write_done));
  }
  for (cl_event e : {write_done, scale_done, prefix_done, block_done}) CHECK(clReleaseEvent(e));
  for (cl_mem m : {a_buf, b_buf, out_buf, prefix_buf, sums_buf, copy_buf})
    CHECK(clReleaseMemObject(m));
  for (cl_kernel k : {scale_add, prefix_sum, block_sum}) CHECK(clReleaseKernel(k));
  CHECK(clReleaseProgram(program));
  CHECK(clReleaseCommandQueue(queue));
  CHECK(clReleaseCommandQueue(side));
  CHECK(clReleaseContext(context));
  return wrong == 0 ? 0 : 3;
}
