// The platform and its devices: what host programs query before they make a context.
#include <fmt/format.h>

#include <cstring>
#include <mutex>
#include <set>

#include "platform/api_install.hpp"
#include "platform/cl_objects.hpp"
#include "platform/platform_settings.hpp"

namespace threefold::platform {
namespace {

constexpr const char* version = "OpenCL 1.2 threefold 0.1.0";

cl_int CL_API_CALL get_platform_ids(cl_uint num_entries, cl_platform_id* platforms,
                                    cl_uint* num_platforms) {
  if ((num_entries == 0 && platforms) || (!platforms && !num_platforms)) return CL_INVALID_VALUE;
  if (platforms) platforms[0] = the_platform();
  if (num_platforms) *num_platforms = 1;
  return CL_SUCCESS;
}

cl_int CL_API_CALL get_platform_info(cl_platform_id platform, cl_platform_info name, size_t size,
                                     void* value, size_t* size_ret) {
  if (platform && platform != the_platform()) return CL_INVALID_PLATFORM;
  switch (name) {
    case CL_PLATFORM_PROFILE:
      return answer_string(size, value, size_ret, "EMBEDDED_PROFILE");  // as the SDK's
    case CL_PLATFORM_VERSION:
      return answer_string(size, value, size_ret, version);
    case CL_PLATFORM_NAME:
      return answer_string(size, value, size_ret, settings().platform_name);
    case CL_PLATFORM_VENDOR:
      return answer_string(size, value, size_ret, "threefold");
    case CL_PLATFORM_EXTENSIONS:
      return answer_string(size, value, size_ret, "cl_khr_icd");
    case CL_PLATFORM_ICD_SUFFIX_KHR:
      return answer_string(size, value, size_ret, "threefold");
    case CL_PLATFORM_HOST_TIMER_RESOLUTION:
      return answer_value<cl_ulong>(size, value, size_ret, 0);
    default:
      return CL_INVALID_VALUE;
  }
}

cl_int CL_API_CALL get_device_ids(cl_platform_id platform, cl_device_type type, cl_uint num_entries,
                                  cl_device_id* devices, cl_uint* num_devices) {
  if (platform && platform != the_platform()) return CL_INVALID_PLATFORM;
  const cl_device_type known = CL_DEVICE_TYPE_DEFAULT | CL_DEVICE_TYPE_CPU | CL_DEVICE_TYPE_GPU |
                               CL_DEVICE_TYPE_ACCELERATOR | CL_DEVICE_TYPE_CUSTOM;
  if (type == 0 || (type != CL_DEVICE_TYPE_ALL && (type & ~known))) return CL_INVALID_DEVICE_TYPE;
  if ((num_entries == 0 && devices) || (!devices && !num_devices)) return CL_INVALID_VALUE;
  std::vector<cl_device_id> found;
  if (type & (CL_DEVICE_TYPE_ACCELERATOR | CL_DEVICE_TYPE_DEFAULT)) found = the_devices();
  if (type == CL_DEVICE_TYPE_DEFAULT && found.size() > 1)
    found.erase(found.begin() + 1, found.end());
  if (found.empty()) return CL_DEVICE_NOT_FOUND;
  if (devices)
    for (cl_uint i = 0; i < num_entries && i < found.size(); ++i) devices[i] = found[i];
  if (num_devices) *num_devices = cl_uint(found.size());
  return CL_SUCCESS;
}

std::string device_name(cl_device_id device) {
  if (device->kind == DeviceKind::golden) return "threefold golden (the reference build)";
  return fmt::format("threefold cycle model : {} ({})", settings().board.name,
                     settings().board.description);
}

cl_int CL_API_CALL get_device_info(cl_device_id device, cl_device_info name, size_t size,
                                   void* value, size_t* size_ret) {
  if (!is_device(device)) return CL_INVALID_DEVICE;
  const bool model = device->kind == DeviceKind::model;
  switch (name) {
    case CL_DEVICE_TYPE:
      return answer_value<cl_device_type>(size, value, size_ret, CL_DEVICE_TYPE_ACCELERATOR);
    case CL_DEVICE_VENDOR_ID:
      return answer_value<cl_uint>(size, value, size_ret, 0x1172);  // Altera's PCI vendor id
    case CL_DEVICE_MAX_COMPUTE_UNITS:
      return answer_value<cl_uint>(size, value, size_ret, 1);
    case CL_DEVICE_MAX_WORK_ITEM_DIMENSIONS:
      return answer_value<cl_uint>(size, value, size_ret, 3);
    case CL_DEVICE_MAX_WORK_ITEM_SIZES: {
      const size_t sizes[3] = {2147483647, 2147483647, 2147483647};
      return answer(size, value, size_ret, sizes, sizeof sizes);
    }
    case CL_DEVICE_MAX_WORK_GROUP_SIZE:
      return answer_value<size_t>(size, value, size_ret, 256 * 1024);
    case CL_DEVICE_ADDRESS_BITS:
      return answer_value<cl_uint>(size, value, size_ret, 64);
    case CL_DEVICE_MAX_MEM_ALLOC_SIZE:
      return answer_value<cl_ulong>(size, value, size_ret, cl_ulong(1) << 31);
    case CL_DEVICE_GLOBAL_MEM_SIZE:
      return answer_value<cl_ulong>(size, value, size_ret, cl_ulong(4) << 30);  // DE5-Net: 4 GB
    case CL_DEVICE_LOCAL_MEM_SIZE:
      return answer_value<cl_ulong>(size, value, size_ret, 16 * 1024);
    case CL_DEVICE_LOCAL_MEM_TYPE:
      return answer_value<cl_device_local_mem_type>(size, value, size_ret, CL_LOCAL);
    case CL_DEVICE_MAX_CONSTANT_BUFFER_SIZE:
      return answer_value<cl_ulong>(size, value, size_ret, 64 * 1024);
    case CL_DEVICE_MAX_PARAMETER_SIZE:
      return answer_value<size_t>(size, value, size_ret, 256);
    case CL_DEVICE_MEM_BASE_ADDR_ALIGN:
      return answer_value<cl_uint>(size, value, size_ret, 1024 * 8);
    case CL_DEVICE_MAX_CLOCK_FREQUENCY:
      return answer_value<cl_uint>(size, value, size_ret, 0);  // per kernel program: the estimate
    case CL_DEVICE_PROFILING_TIMER_RESOLUTION:
      return answer_value<size_t>(size, value, size_ret, 1);
    case CL_DEVICE_ENDIAN_LITTLE:
    case CL_DEVICE_AVAILABLE:
    case CL_DEVICE_COMPILER_AVAILABLE:
    case CL_DEVICE_PREFERRED_INTEROP_USER_SYNC:
      return answer_value<cl_bool>(size, value, size_ret, CL_TRUE);
    case CL_DEVICE_LINKER_AVAILABLE:  // no clLinkProgram
      return answer_value<cl_bool>(size, value, size_ret, CL_FALSE);
    case CL_DEVICE_GLOBAL_MEM_CACHE_TYPE:
      return answer_value<cl_device_mem_cache_type>(size, value, size_ret, CL_NONE);
    case CL_DEVICE_GLOBAL_MEM_CACHE_SIZE:
      return answer_value<cl_ulong>(size, value, size_ret, 0);
    case CL_DEVICE_GLOBAL_MEM_CACHELINE_SIZE:
    case CL_DEVICE_MAX_SAMPLERS:
    case CL_DEVICE_MAX_READ_IMAGE_ARGS:
    case CL_DEVICE_MAX_WRITE_IMAGE_ARGS:
    case CL_DEVICE_PARTITION_MAX_SUB_DEVICES:
      return answer_value<cl_uint>(size, value, size_ret, 0);
    case CL_DEVICE_MAX_CONSTANT_ARGS:
      return answer_value<cl_uint>(size, value, size_ret, 8);
    case CL_DEVICE_MIN_DATA_TYPE_ALIGN_SIZE:
      return answer_value<cl_uint>(size, value, size_ret, 128);
    case CL_DEVICE_IMAGE2D_MAX_WIDTH:
    case CL_DEVICE_IMAGE2D_MAX_HEIGHT:
    case CL_DEVICE_IMAGE3D_MAX_WIDTH:
    case CL_DEVICE_IMAGE3D_MAX_HEIGHT:
    case CL_DEVICE_IMAGE3D_MAX_DEPTH:
    case CL_DEVICE_IMAGE_MAX_BUFFER_SIZE:
    case CL_DEVICE_IMAGE_MAX_ARRAY_SIZE:
      return answer_value<size_t>(size, value, size_ret, 0);
    case CL_DEVICE_DOUBLE_FP_CONFIG:
    case CL_DEVICE_HALF_FP_CONFIG:
      return answer_value<cl_device_fp_config>(size, value, size_ret, 0);
    case CL_DEVICE_PARTITION_PROPERTIES:
    case CL_DEVICE_PARTITION_TYPE:
      return answer_value<cl_device_partition_property>(size, value, size_ret, 0);
    case CL_DEVICE_PARTITION_AFFINITY_DOMAIN:
      return answer_value<cl_device_affinity_domain>(size, value, size_ret, 0);
    case CL_DEVICE_IMAGE_SUPPORT:
    case CL_DEVICE_ERROR_CORRECTION_SUPPORT:
    case CL_DEVICE_HOST_UNIFIED_MEMORY:
      return answer_value<cl_bool>(size, value, size_ret, CL_FALSE);
    case CL_DEVICE_EXECUTION_CAPABILITIES:
      return answer_value<cl_device_exec_capabilities>(size, value, size_ret, CL_EXEC_KERNEL);
    case CL_DEVICE_QUEUE_PROPERTIES:
      return answer_value<cl_command_queue_properties>(
          size, value, size_ret,
          CL_QUEUE_PROFILING_ENABLE | CL_QUEUE_OUT_OF_ORDER_EXEC_MODE_ENABLE);
    case CL_DEVICE_SINGLE_FP_CONFIG:
      return answer_value<cl_device_fp_config>(size, value, size_ret,
                                               CL_FP_ROUND_TO_NEAREST | CL_FP_INF_NAN);
    case CL_DEVICE_NAME:
      return answer_string(size, value, size_ret, device_name(device));
    case CL_DEVICE_VENDOR:
      return answer_string(size, value, size_ret, "threefold");
    case CL_DRIVER_VERSION:
      return answer_string(size, value, size_ret, "0.1.0");
    case CL_DEVICE_PROFILE:
      return answer_string(size, value, size_ret, "EMBEDDED_PROFILE");
    case CL_DEVICE_VERSION:
      return answer_string(size, value, size_ret,
                           model ? "OpenCL 1.2 threefold cycle model" : "OpenCL 1.2 threefold");
    case CL_DEVICE_OPENCL_C_VERSION:
      return answer_string(size, value, size_ret, "OpenCL C 1.2");
    case CL_DEVICE_EXTENSIONS:
      return answer_string(size, value, size_ret, "cl_khr_byte_addressable_store cl_khr_icd");
    case CL_DEVICE_BUILT_IN_KERNELS:
      return answer_string(size, value, size_ret, "");
    case CL_DEVICE_PLATFORM:
      return answer_value<cl_platform_id>(size, value, size_ret, the_platform());
    case CL_DEVICE_PARENT_DEVICE:
      return answer_value<cl_device_id>(size, value, size_ret, nullptr);
    case CL_DEVICE_REFERENCE_COUNT:
      return answer_value<cl_uint>(size, value, size_ret, 1);
    case CL_DEVICE_PREFERRED_VECTOR_WIDTH_CHAR:
    case CL_DEVICE_PREFERRED_VECTOR_WIDTH_SHORT:
    case CL_DEVICE_PREFERRED_VECTOR_WIDTH_INT:
    case CL_DEVICE_PREFERRED_VECTOR_WIDTH_LONG:
    case CL_DEVICE_PREFERRED_VECTOR_WIDTH_FLOAT:
    case CL_DEVICE_NATIVE_VECTOR_WIDTH_CHAR:
    case CL_DEVICE_NATIVE_VECTOR_WIDTH_SHORT:
    case CL_DEVICE_NATIVE_VECTOR_WIDTH_INT:
    case CL_DEVICE_NATIVE_VECTOR_WIDTH_LONG:
    case CL_DEVICE_NATIVE_VECTOR_WIDTH_FLOAT:
      return answer_value<cl_uint>(size, value, size_ret, 1);
    case CL_DEVICE_PREFERRED_VECTOR_WIDTH_DOUBLE:
    case CL_DEVICE_NATIVE_VECTOR_WIDTH_DOUBLE:
    case CL_DEVICE_PREFERRED_VECTOR_WIDTH_HALF:
    case CL_DEVICE_NATIVE_VECTOR_WIDTH_HALF:
      return answer_value<cl_uint>(size, value, size_ret, 0);
    case CL_DEVICE_PRINTF_BUFFER_SIZE:
      return answer_value<size_t>(size, value, size_ret, 0);
    default:
      return CL_INVALID_VALUE;
  }
}

cl_int CL_API_CALL retain_device(cl_device_id device) {
  return is_device(device) ? CL_SUCCESS : CL_INVALID_DEVICE;
}

cl_int CL_API_CALL unload_platform_compiler(cl_platform_id platform) {
  return platform == the_platform() ? CL_SUCCESS : CL_INVALID_PLATFORM;
}
cl_int CL_API_CALL unload_compiler() { return CL_SUCCESS; }

void* CL_API_CALL get_extension_function_address_for_platform(cl_platform_id platform,
                                                              const char* name) {
  if (platform != the_platform() || !name) return nullptr;
  return extension_function(name);
}

void* CL_API_CALL get_extension_function_address(const char* name) {
  return name ? extension_function(name) : nullptr;
}

}  // namespace

void* extension_function(const char* name) {
  if (std::strcmp(name, "clIcdGetPlatformIDsKHR") == 0)
    return reinterpret_cast<void*>(&get_platform_ids);
  // ocl-icd asks for this one by name before it trusts the platform's dispatch table.
  if (std::strcmp(name, "clGetPlatformInfo") == 0)
    return reinterpret_cast<void*>(&get_platform_info);
  if (void* function = host_pipe_extension_function(name)) return function;
  // Asked for but not here (the SDK's clMapHostPipeIntelFPGA, say): NULL, as the API says, and
  // a note of which one, once.
  static std::mutex mutex;
  static std::set<std::string> said;
  std::lock_guard lock(mutex);
  if (said.insert(name).second)
    fmt::print(stderr, "threefold platform: no extension function {} (it answers NULL)\n", name);
  return nullptr;
}

void install_platform_api(cl_icd_dispatch& t) {
  t.clGetPlatformIDs = get_platform_ids;
  t.clGetPlatformInfo = get_platform_info;
  t.clGetDeviceIDs = get_device_ids;
  t.clGetDeviceInfo = get_device_info;
  t.clRetainDevice = retain_device;
  t.clReleaseDevice = retain_device;
  t.clUnloadPlatformCompiler = unload_platform_compiler;
  t.clUnloadCompiler = unload_compiler;
  t.clGetExtensionFunctionAddressForPlatform = get_extension_function_address_for_platform;
  t.clGetExtensionFunctionAddress = get_extension_function_address;
}

}  // namespace threefold::platform
