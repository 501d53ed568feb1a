// What the platform tests' host programs share, written the way the SDK's example host programs
// are (their AOCL utilities are not ours to copy): find a platform by part of its name, load an
// .aocx or a kernel source, stop with the OpenCL error code on any failure.
#pragma once
#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#include <CL/cl.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#define CHECK(call)                                                             \
  do {                                                                          \
    const cl_int check_status_ = (call);                                        \
    if (check_status_ != CL_SUCCESS) {                                          \
      std::fprintf(stderr, "%s:%d: %s failed: %d\n", __FILE__, __LINE__, #call, \
                   int(check_status_));                                         \
      std::exit(1);                                                             \
    }                                                                           \
  } while (0)

struct HostOptions {
  std::string platform = "Intel(R) FPGA SDK for OpenCL";
  std::string aocx, source;  // one of them
  bool timing = false;
  std::vector<std::string> flags;  // the program's own (--forget-producer, ...)
  bool has(const char* flag) const {
    return std::find(flags.begin(), flags.end(), flag) != flags.end();
  }
};

inline HostOptions parse_host_options(int argc, char** argv) {
  HostOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--platform" && i + 1 < argc)
      o.platform = argv[++i];
    else if (a == "--aocx" && i + 1 < argc)
      o.aocx = argv[++i];
    else if (a == "--source" && i + 1 < argc)
      o.source = argv[++i];
    else if (a == "--timing")
      o.timing = true;
    else
      o.flags.push_back(a);
  }
  if (o.aocx.empty() == o.source.empty()) {
    std::fprintf(stderr, "usage: %s --aocx FILE | --source FILE [--platform NAME] [--timing]\n",
                 argv[0]);
    std::exit(2);
  }
  return o;
}

inline std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The first platform whose name contains `name_part` (case-insensitive).
inline cl_platform_id find_platform(const std::string& name_part) {
  cl_uint count = 0;
  CHECK(clGetPlatformIDs(0, nullptr, &count));
  std::vector<cl_platform_id> platforms(count);
  CHECK(clGetPlatformIDs(count, platforms.data(), nullptr));
  for (cl_platform_id p : platforms) {
    char name[256] = {};
    CHECK(clGetPlatformInfo(p, CL_PLATFORM_NAME, sizeof name, name, nullptr));
    if (lower(name).find(lower(name_part)) != std::string::npos) return p;
  }
  std::fprintf(stderr, "no OpenCL platform named like '%s'\n", name_part.c_str());
  std::exit(1);
}

// The first device of `type` on the platform named like `name_part`, and a context for it.
struct HostDevice {
  cl_device_id device = nullptr;
  cl_context context = nullptr;
};

inline HostDevice open_device(const std::string& name_part, cl_device_type type) {
  HostDevice d;
  CHECK(clGetDeviceIDs(find_platform(name_part), type, 1, &d.device, nullptr));
  cl_int status = CL_SUCCESS;
  d.context = clCreateContext(nullptr, 1, &d.device, nullptr, nullptr, &status);
  CHECK(status);
  return d;
}

inline cl_command_queue make_queue(const HostDevice& d, cl_command_queue_properties properties) {
  cl_int status = CL_SUCCESS;
  cl_command_queue queue = clCreateCommandQueue(d.context, d.device, properties, &status);
  CHECK(status);
  return queue;
}

inline std::vector<unsigned char> load_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "%s: cannot read\n", path.c_str());
    std::exit(1);
  }
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline cl_program build_program(cl_context context, cl_device_id device, const HostOptions& o) {
  cl_int status = CL_SUCCESS;
  cl_program program = nullptr;
  if (!o.aocx.empty()) {
    const std::vector<unsigned char> binary = load_file(o.aocx);
    const unsigned char* bytes = binary.data();
    const size_t length = binary.size();
    cl_int binary_status = CL_SUCCESS;
    program =
        clCreateProgramWithBinary(context, 1, &device, &length, &bytes, &binary_status, &status);
  } else {
    const std::vector<unsigned char> text = load_file(o.source);
    const std::string source(text.begin(), text.end());
    const char* chars = source.c_str();
    program = clCreateProgramWithSource(context, 1, &chars, nullptr, &status);
  }
  CHECK(status);
  if (clBuildProgram(program, 1, &device, "", nullptr, nullptr) != CL_SUCCESS) {
    size_t size = 0;
    clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, 0, nullptr, &size);
    std::string log(size, '\0');
    clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, size, log.data(), nullptr);
    std::fprintf(stderr, "build failed:\n%s\n", log.c_str());
    std::exit(1);
  }
  return program;
}

// FNV-1a of a buffer's bytes: what the tests compare between devices.
inline unsigned long long fnv1a(const void* data, size_t bytes) {
  unsigned long long h = 1469598103934665603ull;
  for (size_t i = 0; i < bytes; ++i)
    h = (h ^ static_cast<const unsigned char*>(data)[i]) * 1099511628211ull;
  return h;
}

inline double elapsed_us(cl_event event) {
  cl_ulong start = 0, end = 0;
  CHECK(clGetEventProfilingInfo(event, CL_PROFILING_COMMAND_START, sizeof start, &start, nullptr));
  CHECK(clGetEventProfilingInfo(event, CL_PROFILING_COMMAND_END, sizeof end, &end, nullptr));
  return double(end - start) / 1e3;
}
