// A host program that streams through the SDK's host pipes (cl_intel_fpga_host_pipe), the way
// the SDK's documentation shows them: clCreatePipe with CL_MEM_HOST_WRITE_ONLY / READ_ONLY,
// clSetKernelArg, the two tasks enqueued once, then clWritePipeIntelFPGA / clReadPipeIntelFPGA
// (found through clGetExtensionFunctionAddressForPlatform) value by value: the host writes while
// the pipe takes values and reads whatever has come back when it does not. The first values go
// before the kernels are enqueued (the runtime keeps them for the kernel); after the stream, a
// blocking read of a buffer the last kernel writes at its end, on that kernel's queue.
//   --write-all-first  writes the whole stream before reading anything: with pipes shallower
//                      than the stream the kernels and the host wait for each other for ever;
//                      on threefold the program ends with the deadlock report (exit 4).
//   --finish-first     calls clFinish before any pipe call: the kernels wait for the host, the
//                      host for them (exit 4 with the report on threefold)
//   --count N          values in the stream (default 5000); --depth D the pipes' depth (16)
// clCreatePipe is OpenCL 2.0; the rest of the program is 1.2, clCreateCommandQueue included.
#define CL_TARGET_OPENCL_VERSION 200
#define CL_USE_DEPRECATED_OPENCL_1_2_APIS
#include "host_support.hpp"

#define CL_PIPE_FULL -1111  // CL/cl_ext_intelfpga.h, which only the SDK installs
#define CL_PIPE_EMPTY -1112

typedef cl_int(CL_API_CALL* ReadPipeFn)(cl_mem pipe, void* ptr);
typedef cl_int(CL_API_CALL* WritePipeFn)(cl_mem pipe, const void* ptr);

int option_int(const HostOptions& o, const char* flag, int fallback) {
  for (size_t i = 0; i + 1 < o.flags.size(); ++i)
    if (o.flags[i] == flag) return std::atoi(o.flags[i + 1].c_str());
  return fallback;
}

int main(int argc, char** argv) {
  const HostOptions options = parse_host_options(argc, argv);
  const int count = option_int(options, "--count", 5000);
  const int depth = option_int(options, "--depth", 16);
  const int factor = 3;
  cl_platform_id platform = find_platform(options.platform);
  const auto read_pipe = reinterpret_cast<ReadPipeFn>(
      clGetExtensionFunctionAddressForPlatform(platform, "clReadPipeIntelFPGA"));
  const auto write_pipe = reinterpret_cast<WritePipeFn>(
      clGetExtensionFunctionAddressForPlatform(platform, "clWritePipeIntelFPGA"));
  if (!read_pipe || !write_pipe) {
    std::fprintf(stderr, "the platform has no host pipe functions (cl_intel_fpga_host_pipe)\n");
    return 1;
  }
  const HostDevice d = open_device(options.platform, CL_DEVICE_TYPE_ACCELERATOR);
  cl_int status = CL_SUCCESS;
  cl_command_queue scale_queue = make_queue(d, CL_QUEUE_PROFILING_ENABLE);
  cl_command_queue accumulate_queue = make_queue(d, CL_QUEUE_PROFILING_ENABLE);
  cl_program program = build_program(d.context, d.device, options);
  cl_kernel scale = clCreateKernel(program, "scale", &status);
  CHECK(status);
  cl_kernel accumulate = clCreateKernel(program, "accumulate", &status);
  CHECK(status);
  cl_mem host_in = clCreatePipe(d.context, CL_MEM_HOST_WRITE_ONLY, sizeof(cl_int4), cl_uint(depth),
                                nullptr, &status);
  CHECK(status);
  cl_mem host_out = clCreatePipe(d.context, CL_MEM_HOST_READ_ONLY, sizeof(cl_int4), cl_uint(depth),
                                 nullptr, &status);
  CHECK(status);
  CHECK(clSetKernelArg(scale, 0, sizeof(cl_mem), &host_in));
  CHECK(clSetKernelArg(scale, 1, sizeof(int), &count));
  CHECK(clSetKernelArg(scale, 2, sizeof(int), &factor));
  CHECK(clSetKernelArg(accumulate, 0, sizeof(cl_mem), &host_out));
  CHECK(clSetKernelArg(accumulate, 1, sizeof(int), &count));
  cl_mem total_buf =
      clCreateBuffer(d.context, CL_MEM_WRITE_ONLY, sizeof(cl_int4), nullptr, &status);
  CHECK(status);
  CHECK(clSetKernelArg(accumulate, 2, sizeof(cl_mem), &total_buf));

  std::vector<cl_int4> in(static_cast<size_t>(count)), out;
  for (int i = 0; i < count; ++i) in[size_t(i)] = {{(i * 7919) % 1009 - 500, i % 17, -i % 5, i}};
  int written = 0;
  for (; written < count && written < depth / 2; ++written)  // kept until the kernel runs
    CHECK(write_pipe(host_in, &in[size_t(written)]));
  cl_event scale_done = nullptr, accumulate_done = nullptr;
  CHECK(clEnqueueTask(scale_queue, scale, 0, nullptr, &scale_done));
  CHECK(clEnqueueTask(accumulate_queue, accumulate, 0, nullptr, &accumulate_done));
  CHECK(clFlush(scale_queue));
  CHECK(clFlush(accumulate_queue));
  if (options.has("--finish-first")) CHECK(clFinish(accumulate_queue));

  const bool write_all_first = options.has("--write-all-first");
  unsigned long long full = 0, empty = 0;
  while (int(out.size()) < count) {
    if (written < count) {
      const cl_int w = write_pipe(host_in, &in[size_t(written)]);
      if (w == CL_SUCCESS) {
        ++written;
        continue;
      }
      if (w != CL_PIPE_FULL) CHECK(w);
      ++full;
      if (write_all_first) continue;
    }
    cl_int4 value;
    const cl_int r = read_pipe(host_out, &value);
    if (r == CL_SUCCESS)
      out.push_back(value);
    else if (r == CL_PIPE_EMPTY)
      ++empty;
    else
      CHECK(r);
  }
  cl_int4 total;
  cl_event read_done = nullptr;
  CHECK(clEnqueueReadBuffer(accumulate_queue, total_buf, CL_TRUE, 0, sizeof total, &total, 0,
                            nullptr, &read_done));
  // In order on its queue: the read starts once the kernel has ended.
  cl_ulong read_start = 0, kernel_end = 0;
  CHECK(clGetEventProfilingInfo(read_done, CL_PROFILING_COMMAND_START, sizeof read_start,
                                &read_start, nullptr));
  CHECK(clGetEventProfilingInfo(accumulate_done, CL_PROFILING_COMMAND_END, sizeof kernel_end,
                                &kernel_end, nullptr));
  CHECK(clFinish(scale_queue));
  CHECK(clFinish(accumulate_queue));

  int wrong = 0;
  int sum[4] = {0, 0, 0, 0};
  for (int i = 0; i < count; ++i) {
    const int bias[4] = {i, -i, 1, 0};
    for (int c = 0; c < 4; ++c) {
      sum[c] += in[size_t(i)].s[c] * factor + bias[c];
      wrong += out[size_t(i)].s[c] != sum[c];
    }
  }
  for (int c = 0; c < 4; ++c) wrong += total.s[c] != sum[c];
  std::printf("total read after the kernel ended: %s\n", read_start >= kernel_end ? "yes" : "no");
  wrong += read_start < kernel_end;
  std::printf("host_out hash %016llx, %d values, last (%d, %d, %d, %d), wrong %d\n",
              fnv1a(out.data(), sizeof(cl_int4) * out.size()), count, sum[0], sum[1], sum[2],
              sum[3], wrong);
  if (options.timing) {
    std::printf("time scale_us %.3f\n", elapsed_us(scale_done));
    std::printf("time accumulate_us %.3f\n", elapsed_us(accumulate_done));
    std::printf("calls full %llu empty %llu\n", full, empty);
  }
  std::printf("%s\n", wrong == 0 ? "PASSED" : "FAILED");
  clReleaseEvent(scale_done);
  clReleaseEvent(accumulate_done);
  clReleaseEvent(read_done);
  clReleaseMemObject(host_in);
  clReleaseMemObject(host_out);
  clReleaseMemObject(total_buf);
  clReleaseKernel(scale);
  clReleaseKernel(accumulate);
  clReleaseProgram(program);
  clReleaseCommandQueue(scale_queue);
  clReleaseCommandQueue(accumulate_queue);
  clReleaseContext(d.context);
  return wrong == 0 ? 0 : 3;
}
