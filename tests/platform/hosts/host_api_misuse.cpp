// API misuse a host program can make, and the error code a conforming implementation answers
// with (OpenCL 1.2's reference pages). Exits 0 when every call got its code, 1 otherwise;
// --out-of-bounds launches past the buffers' end (threefold ends the program, status 1);
// --no-use-after-release skips the released-buffer check (undefined behaviour on many
// implementations, PoCL among them), --threefold adds the checks of threefold's own binaries.
#define CL_USE_DEPRECATED_OPENCL_1_1_APIS
#include "host_support.hpp"

static int failures = 0;

static void expect(const char* what, cl_int got, cl_int want) {
  std::printf("%-52s %s (%d)\n", what, got == want ? "ok" : "WRONG", int(got));
  if (got != want) ++failures;
}

int main(int argc, char** argv) {
  const HostOptions options = parse_host_options(argc, argv);
  const HostDevice d = open_device(options.platform, CL_DEVICE_TYPE_ALL);
  cl_device_id device = d.device;
  cl_context context = d.context;
  cl_int status = CL_SUCCESS;
  cl_command_queue queue = make_queue(d, 0);
  cl_program program = build_program(context, device, options);
  cl_kernel kernel = clCreateKernel(program, "scale_add", &status);
  CHECK(status);
  const size_t bytes = sizeof(int) * 64;
  cl_mem buffer = clCreateBuffer(context, CL_MEM_READ_WRITE, bytes, nullptr, &status);
  CHECK(status);
  int value = 1;
  long long wide = 1;
  std::vector<int> host(128);

  cl_kernel missing = clCreateKernel(program, "no_such_kernel", &status);
  expect("clCreateKernel of a name the program lacks", status, CL_INVALID_KERNEL_NAME);
  (void)missing;
  clCreateBuffer(context, CL_MEM_READ_WRITE, 0, nullptr, &status);
  expect("clCreateBuffer of 0 bytes", status, CL_INVALID_BUFFER_SIZE);
  clCreateBuffer(context, CL_MEM_USE_HOST_PTR, bytes, nullptr, &status);
  expect("clCreateBuffer USE_HOST_PTR without a pointer", status, CL_INVALID_HOST_PTR);
  expect("clSetKernelArg index past the last parameter",
         clSetKernelArg(kernel, 9, sizeof(cl_mem), &buffer), CL_INVALID_ARG_INDEX);
  expect("clSetKernelArg of an int for a buffer parameter",
         clSetKernelArg(kernel, 0, sizeof(int), &value), CL_INVALID_ARG_SIZE);
  expect("clSetKernelArg of 8 bytes for an int parameter",
         clSetKernelArg(kernel, 3, sizeof wide, &wide), CL_INVALID_ARG_SIZE);
  expect("clSetKernelArg of no value for an int parameter",
         clSetKernelArg(kernel, 3, sizeof(int), nullptr), CL_INVALID_ARG_VALUE);
  const size_t global = 64, bad_local = 32, good_local = 64;
  expect(
      "clEnqueueNDRangeKernel before every argument is set",
      clEnqueueNDRangeKernel(queue, kernel, 1, nullptr, &global, &good_local, 0, nullptr, nullptr),
      CL_INVALID_KERNEL_ARGS);
  for (cl_uint i = 0; i < 3; ++i) CHECK(clSetKernelArg(kernel, i, sizeof(cl_mem), &buffer));
  CHECK(clSetKernelArg(kernel, 3, sizeof(int), &value));
  expect(
      "clEnqueueNDRangeKernel local size against reqd_work_group_size",
      clEnqueueNDRangeKernel(queue, kernel, 1, nullptr, &global, &bad_local, 0, nullptr, nullptr),
      CL_INVALID_WORK_GROUP_SIZE);
  expect("clEnqueueNDRangeKernel no local size for reqd_work_group_size",
         clEnqueueNDRangeKernel(queue, kernel, 1, nullptr, &global, nullptr, 0, nullptr, nullptr),
         CL_INVALID_WORK_GROUP_SIZE);
  expect("clEnqueueNDRangeKernel with 4 dimensions",
         clEnqueueNDRangeKernel(queue, kernel, 4, nullptr, &global, nullptr, 0, nullptr, nullptr),
         CL_INVALID_WORK_DIMENSION);
  expect(
      "clEnqueueReadBuffer past the buffer's end",
      clEnqueueReadBuffer(queue, buffer, CL_TRUE, 0, 2 * bytes, host.data(), 0, nullptr, nullptr),
      CL_INVALID_VALUE);
  expect("clEnqueueWriteBuffer with a wait list of 1 and no list",
         clEnqueueWriteBuffer(queue, buffer, CL_TRUE, 0, bytes, host.data(), 1, nullptr, nullptr),
         CL_INVALID_EVENT_WAIT_LIST);
  cl_uint num_args = 0;
  CHECK(clGetKernelInfo(kernel, CL_KERNEL_NUM_ARGS, sizeof num_args, &num_args, nullptr));
  expect("clGetKernelInfo CL_KERNEL_NUM_ARGS is 4", num_args == 4 ? CL_SUCCESS : CL_INVALID_VALUE,
         CL_SUCCESS);
  char tiny[2];
  expect("clGetDeviceInfo into too small a buffer",
         clGetDeviceInfo(device, CL_DEVICE_NAME, sizeof tiny, tiny, nullptr), CL_INVALID_VALUE);
  if (options.has("--out-of-bounds")) {
    // 128 work-items over 64-int buffers: a real board writes past the buffer's end (anything
    // may follow); threefold stops the program with the kernel, buffer, index and line.
    const size_t too_many = 128;
    CHECK(clEnqueueNDRangeKernel(queue, kernel, 1, nullptr, &too_many, &good_local, 0, nullptr,
                                 nullptr));
  }
  CHECK(clFinish(queue));
  CHECK(clReleaseMemObject(buffer));
  if (!options.has("--no-use-after-release")) {
    expect("clEnqueueReadBuffer of a released buffer",
           clEnqueueReadBuffer(queue, buffer, CL_TRUE, 0, bytes, host.data(), 0, nullptr, nullptr),
           CL_INVALID_MEM_OBJECT);
    expect("clReleaseMemObject of a released buffer", clReleaseMemObject(buffer),
           CL_INVALID_MEM_OBJECT);
  }
  if (options.has("--threefold")) {
    const unsigned char junk[] = "not an aocx";
    const unsigned char* junk_ptr = junk;
    const size_t junk_size = sizeof junk;
    cl_int binary_status = 0;
    clCreateProgramWithBinary(context, 1, &device, &junk_size, &junk_ptr, &binary_status, &status);
    expect("clCreateProgramWithBinary of bytes that are no .aocx", status, CL_INVALID_BINARY);
    cl_mem image = clCreateImage2D(context, CL_MEM_READ_ONLY, nullptr, 4, 4, 0, nullptr, &status);
    expect("clCreateImage2D (images: not supported)", status, CL_INVALID_OPERATION);
    (void)image;
  }
  clReleaseKernel(kernel);
  clReleaseProgram(program);
  clReleaseCommandQueue(queue);
  clReleaseContext(context);
  std::printf("%d wrong\n", failures);
  return failures == 0 ? 0 : 1;
}
