#pragma once
// OpenCL errors by name, as exceptions.
#define CL_TARGET_OPENCL_VERSION 300
#include <CL/cl.h>

#include <stdexcept>
#include <string>

namespace threefold {

const char* opencl_error_name(cl_int code);

class OpenClError : public std::runtime_error {
 public:
  OpenClError(const std::string& call, cl_int code, const std::string& detail = "");
  cl_int code() const { return code_; }

 private:
  cl_int code_;
};

// Throws OpenClError naming `call` unless `code` is CL_SUCCESS.
inline void cl_check(cl_int code, const char* call) {
  if (code != CL_SUCCESS) throw OpenClError(call, code);
}

}  // namespace threefold
