// A host program for kernels joined by channels, the way SDK host programs drive them: one
// queue per kernel, the consumer enqueued before its producer, both flushed, then finished.
// The autorun kernel between them is never enqueued. --forget-producer leaves the producer
// out, so the consumer waits for ever: on threefold the program ends with the deadlock report.
#include "host_support.hpp"

int main(int argc, char** argv) {
  const HostOptions options = parse_host_options(argc, argv);
  const HostDevice d = open_device(options.platform, CL_DEVICE_TYPE_ACCELERATOR);
  cl_device_id device = d.device;
  cl_context context = d.context;
  cl_int status = CL_SUCCESS;
  cl_command_queue producer_queue = make_queue(d, CL_QUEUE_PROFILING_ENABLE);
  cl_command_queue consumer_queue = make_queue(d, CL_QUEUE_PROFILING_ENABLE);
  cl_program program = build_program(context, device, options);
  cl_kernel producer = clCreateKernel(program, "producer", &status);
  CHECK(status);
  cl_kernel consumer = clCreateKernel(program, "consumer", &status);
  CHECK(status);

  const int n = 1000;
  std::vector<int> in(n);
  for (int i = 0; i < n; ++i) in[i] = (i * 7919) % 1009 - 500;
  cl_mem in_buf = clCreateBuffer(context, CL_MEM_READ_ONLY, sizeof(int) * n, nullptr, &status);
  CHECK(status);
  cl_mem out_buf =
      clCreateBuffer(context, CL_MEM_WRITE_ONLY, sizeof(int) * (n + 1), nullptr, &status);
  CHECK(status);
  CHECK(clEnqueueWriteBuffer(producer_queue, in_buf, CL_TRUE, 0, sizeof(int) * n, in.data(), 0,
                             nullptr, nullptr));

  CHECK(clSetKernelArg(consumer, 0, sizeof(cl_mem), &out_buf));
  CHECK(clSetKernelArg(consumer, 1, sizeof(int), &n));
  CHECK(clSetKernelArg(producer, 0, sizeof(cl_mem), &in_buf));
  CHECK(clSetKernelArg(producer, 1, sizeof(int), &n));
  cl_event consumer_done = nullptr, producer_done = nullptr;
  CHECK(clEnqueueTask(consumer_queue, consumer, 0, nullptr, &consumer_done));
  CHECK(clFlush(consumer_queue));
  if (!options.has("--forget-producer")) {
    CHECK(clEnqueueTask(producer_queue, producer, 0, nullptr, &producer_done));
    CHECK(clFlush(producer_queue));
  }
  CHECK(clFinish(consumer_queue));
  CHECK(clFinish(producer_queue));

  std::vector<int> out(n + 1);
  CHECK(clEnqueueReadBuffer(consumer_queue, out_buf, CL_TRUE, 0, sizeof(int) * (n + 1), out.data(),
                            0, nullptr, nullptr));
  int wrong = 0;
  unsigned checksum = 0;  // wraps, as the kernel's
  for (int i = 0; i < n; ++i) {
    wrong += out[i] != 2 * in[i] + 1;
    checksum = checksum * 31u + unsigned(2 * in[i] + 1);
  }
  wrong += out[n] != int(checksum);
  std::printf("consumer out hash %016llx checksum %d wrong %d\n",
              fnv1a(out.data(), sizeof(int) * (n + 1)), out[n], wrong);
  if (options.timing) {
    std::printf("time producer_us %.3f\n", elapsed_us(producer_done));
    std::printf("time consumer_us %.3f\n", elapsed_us(consumer_done));
  }
  std::printf("%s\n", wrong == 0 ? "PASSED" : "FAILED");
  clReleaseEvent(consumer_done);
  if (producer_done) clReleaseEvent(producer_done);
  clReleaseMemObject(in_buf);
  clReleaseMemObject(out_buf);
  clReleaseKernel(producer);
  clReleaseKernel(consumer);
  clReleaseProgram(program);
  clReleaseCommandQueue(producer_queue);
  clReleaseCommandQueue(consumer_queue);
  clReleaseContext(context);
  return wrong == 0 ? 0 : 3;
}
