// Programs from an .aocx of `threefold aoc` or from source, their builds, kernels and arguments.
#include <fmt/format.h>

#include <cstring>
#include <sstream>

#include "estimator/channel_graph.hpp"
#include "frontend/sdk_hls.hpp"
#include "platform/aocx_file.hpp"
#include "platform/api_install.hpp"
#include "platform/enqueue.hpp"
#include "platform/platform_lock.hpp"
#include "platform/platform_settings.hpp"

namespace threefold::platform {
namespace {

cl_program make_program(cl_context c, std::vector<cl_device_id> devices) {
  auto* p = new _cl_program();
  p->dispatch = dispatch_table();
  p->context = c;
  p->devices = std::move(devices);
  register_object(p, ObjectKind::program);
  retain_context(c);
  return p;
}

cl_program CL_API_CALL create_program_with_source(cl_context c, cl_uint count, const char** strings,
                                                  const size_t* lengths, cl_int* errcode_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(c)) return with_error<cl_program>(errcode_ret, CL_INVALID_CONTEXT, nullptr);
  if (count == 0 || !strings) return with_error<cl_program>(errcode_ret, CL_INVALID_VALUE, nullptr);
  std::string text;
  for (cl_uint i = 0; i < count; ++i) {
    if (!strings[i]) return with_error<cl_program>(errcode_ret, CL_INVALID_VALUE, nullptr);
    text += lengths && lengths[i] ? std::string(strings[i], lengths[i]) : std::string(strings[i]);
  }
  cl_program p = make_program(c, c->devices);
  p->source_text = std::move(text);
  return with_error(errcode_ret, CL_SUCCESS, p);
}

cl_program CL_API_CALL create_program_with_binary(cl_context c, cl_uint num_devices,
                                                  const cl_device_id* devices,
                                                  const size_t* lengths,
                                                  const unsigned char** binaries,
                                                  cl_int* binary_status, cl_int* errcode_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(c)) return with_error<cl_program>(errcode_ret, CL_INVALID_CONTEXT, nullptr);
  if (num_devices == 0 || !devices || !lengths || !binaries)
    return with_error<cl_program>(errcode_ret, CL_INVALID_VALUE, nullptr);
  for (cl_uint i = 0; i < num_devices; ++i)
    if (std::find(c->devices.begin(), c->devices.end(), devices[i]) == c->devices.end())
      return with_error<cl_program>(errcode_ret, CL_INVALID_DEVICE, nullptr);
  bool all_good = true;
  for (cl_uint i = 0; i < num_devices; ++i) {
    cl_int status = CL_SUCCESS;
    if (!binaries[i] || lengths[i] == 0) {
      status = CL_INVALID_VALUE;
    } else {
      try {
        parse_aocx(std::string_view(reinterpret_cast<const char*>(binaries[i]), lengths[i]),
                   fmt::format("the binary for device {} of clCreateProgramWithBinary", i));
      } catch (const AocxError& e) {
        fmt::print(stderr, "threefold platform: {}\n", e.what());
        status = CL_INVALID_BINARY;
      }
    }
    if (binary_status) binary_status[i] = status;
    all_good = all_good && status == CL_SUCCESS;
  }
  if (!all_good) {
    for (cl_uint i = 0; i < num_devices; ++i)
      if (!binaries[i] || lengths[i] == 0)
        return with_error<cl_program>(errcode_ret, CL_INVALID_VALUE, nullptr);
    return with_error<cl_program>(errcode_ret, CL_INVALID_BINARY, nullptr);
  }
  cl_program p = make_program(c, std::vector<cl_device_id>(devices, devices + num_devices));
  p->binary.assign(binaries[0], binaries[0] + lengths[0]);
  return with_error(errcode_ret, CL_SUCCESS, p);
}

cl_int CL_API_CALL retain_program(cl_program p) {
  std::lock_guard lock(api_mutex());
  if (!alive(p)) return CL_INVALID_PROGRAM;
  ++p->count.references;
  return CL_SUCCESS;
}

void release_program(cl_program p) {
  if (--p->count.references > 0) return;
  p->count.alive = false;
  p->built.reset();
  release_context(p->context);
}

cl_int CL_API_CALL release_program_api(cl_program p) {
  std::lock_guard lock(api_mutex());
  if (!alive(p)) return CL_INVALID_PROGRAM;
  release_program(p);
  return CL_SUCCESS;
}

// clBuildProgram's options as aoc's: -D NAME[=VALUE] and -I DIR (attached or not). Others
// (-cl-std=..., -cl-fast-relaxed-math, ...) are noted in the log and do not change the build.
model::SdkSource source_from_options(const std::string& options, std::string& log) {
  model::SdkSource source;
  std::istringstream words(options);
  std::vector<std::string> list;
  for (std::string w; words >> w;) list.push_back(w);
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string& w = list[i];
    auto value = [&](size_t prefix) -> std::string {
      if (w.size() > prefix) return w.substr(prefix);
      return i + 1 < list.size() ? list[++i] : std::string();
    };
    if (w.starts_with("-D")) {
      const std::string define = value(2);
      const size_t eq = define.find('=');
      source.defines[define.substr(0, eq)] = eq == std::string::npos ? "" : define.substr(eq + 1);
    } else if (w.starts_with("-I")) {
      source.include_dirs.push_back(std::filesystem::absolute(value(2)));
    } else {
      log += fmt::format("note: option '{}' does not change threefold's build\n", w);
    }
  }
  return source;
}

cl_int build(cl_program p, const std::string& options) {
  p->build_log.clear();
  p->build_options = options;
  p->built.reset();  // a failed rebuild leaves no executable
  model::SdkSource source;
  try {
    if (!p->binary.empty()) {
      const AocxFile aocx = parse_aocx(
          std::string_view(reinterpret_cast<const char*>(p->binary.data()), p->binary.size()),
          "the program's binary");
      if (aocx.board != settings().board.name && !aocx.emulator)
        throw AocxError(fmt::format("the .aocx was made for board {}, the device is {}", aocx.board,
                                    settings().board.name));
      source = aocx_source(aocx);
      if (!options.empty())
        p->build_log += "note: the build options of a program from a binary are aoc's\n";
    } else {
      source = source_from_options(options, p->build_log);
      source.file = source_text_file(p->source_text);
    }
    model::SdkModule module = model::compile_sdk_source(source);
    p->build_log += module.warnings;
    model::SdkProgram program = module.program;
    model::prepare_for_hls(module);
    const std::vector<std::string> refusals = model::build_refusals(*module.module, program);
    if (!refusals.empty()) {
      for (const std::string& r : refusals) p->build_log += "error: " + r + "\n";
      p->build_status = CL_BUILD_ERROR;
      return CL_BUILD_PROGRAM_FAILURE;
    }
    auto built = std::make_shared<BuiltProgram>(source, std::move(program));
    // Each device's native build now, so its errors are the build's (and in its log).
    for (cl_device_id d : p->devices) built->native(d->kind);
    p->built = std::move(built);
  } catch (const std::exception& e) {
    p->build_log += e.what();
    if (!p->build_log.empty() && p->build_log.back() != '\n') p->build_log += "\n";
    p->build_status = CL_BUILD_ERROR;
    return CL_BUILD_PROGRAM_FAILURE;
  }
  p->build_status = CL_BUILD_SUCCESS;
  return CL_SUCCESS;
}

cl_int CL_API_CALL build_program(cl_program p, cl_uint num_devices, const cl_device_id* devices,
                                 const char* options, void(CL_CALLBACK* notify)(cl_program, void*),
                                 void* user_data) {
  std::lock_guard lock(api_mutex());
  if (!alive(p)) return CL_INVALID_PROGRAM;
  if ((num_devices > 0) != (devices != nullptr) || (!notify && user_data)) return CL_INVALID_VALUE;
  for (cl_uint i = 0; i < num_devices; ++i)
    if (std::find(p->devices.begin(), p->devices.end(), devices[i]) == p->devices.end())
      return CL_INVALID_DEVICE;
  if (p->kernels_attached > 0) return CL_INVALID_OPERATION;
  const cl_int result = build(p, options ? options : "");
  if (notify) notify(p, user_data);
  return result;
}

std::vector<std::string> kernel_names(cl_program p) {
  std::vector<std::string> names;
  if (p->built)
    for (const model::KernelInfo& k : p->built->program().kernels)
      if (!k.autorun) names.push_back(k.name);
  return names;
}

cl_int CL_API_CALL get_program_info(cl_program p, cl_program_info name, size_t size, void* value,
                                    size_t* size_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(p)) return CL_INVALID_PROGRAM;
  switch (name) {
    case CL_PROGRAM_REFERENCE_COUNT:
      return answer_value<cl_uint>(size, value, size_ret, p->count.references);
    case CL_PROGRAM_CONTEXT:
      return answer_value<cl_context>(size, value, size_ret, p->context);
    case CL_PROGRAM_NUM_DEVICES:
      return answer_value<cl_uint>(size, value, size_ret, cl_uint(p->devices.size()));
    case CL_PROGRAM_DEVICES:
      return answer(size, value, size_ret, p->devices.data(),
                    p->devices.size() * sizeof(cl_device_id));
    case CL_PROGRAM_SOURCE:
      return answer_string(size, value, size_ret, p->source_text);
    case CL_PROGRAM_BINARY_SIZES: {
      std::vector<size_t> sizes(p->devices.size(), p->binary.size());
      return answer(size, value, size_ret, sizes.data(), sizes.size() * sizeof(size_t));
    }
    case CL_PROGRAM_BINARIES: {
      if (size_ret) *size_ret = p->devices.size() * sizeof(unsigned char*);
      if (!value) return CL_SUCCESS;
      if (size < p->devices.size() * sizeof(unsigned char*)) return CL_INVALID_VALUE;
      auto** out = static_cast<unsigned char**>(value);
      for (size_t i = 0; i < p->devices.size(); ++i)
        if (out[i] && !p->binary.empty()) std::memcpy(out[i], p->binary.data(), p->binary.size());
      return CL_SUCCESS;
    }
    case CL_PROGRAM_NUM_KERNELS:
      if (!p->built) return CL_INVALID_PROGRAM_EXECUTABLE;
      return answer_value<size_t>(size, value, size_ret, kernel_names(p).size());
    case CL_PROGRAM_KERNEL_NAMES: {
      if (!p->built) return CL_INVALID_PROGRAM_EXECUTABLE;
      std::string joined;
      for (const std::string& n : kernel_names(p)) joined += (joined.empty() ? "" : ";") + n;
      return answer_string(size, value, size_ret, joined);
    }
    default:
      return CL_INVALID_VALUE;
  }
}

cl_int CL_API_CALL get_program_build_info(cl_program p, cl_device_id device,
                                          cl_program_build_info name, size_t size, void* value,
                                          size_t* size_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(p)) return CL_INVALID_PROGRAM;
  if (std::find(p->devices.begin(), p->devices.end(), device) == p->devices.end())
    return CL_INVALID_DEVICE;
  switch (name) {
    case CL_PROGRAM_BUILD_STATUS:
      return answer_value<cl_build_status>(size, value, size_ret, p->build_status);
    case CL_PROGRAM_BUILD_OPTIONS:
      return answer_string(size, value, size_ret, p->build_options);
    case CL_PROGRAM_BUILD_LOG:
      return answer_string(size, value, size_ret, p->build_log);
    case CL_PROGRAM_BINARY_TYPE:
      return answer_value<cl_program_binary_type>(size, value, size_ret,
                                                  p->build_status == CL_BUILD_SUCCESS
                                                      ? CL_PROGRAM_BINARY_TYPE_EXECUTABLE
                                                      : CL_PROGRAM_BINARY_TYPE_NONE);
    default:
      return CL_INVALID_VALUE;
  }
}

cl_kernel make_kernel(cl_program p, const model::KernelInfo& info) {
  auto* k = new _cl_kernel();
  k->dispatch = dispatch_table();
  k->program = p;
  k->info = &info;
  k->args.resize(info.params.size());
  register_object(k, ObjectKind::kernel);
  ++p->count.references;
  ++p->kernels_attached;
  return k;
}

cl_kernel CL_API_CALL create_kernel(cl_program p, const char* name, cl_int* errcode_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(p)) return with_error<cl_kernel>(errcode_ret, CL_INVALID_PROGRAM, nullptr);
  if (!p->built) return with_error<cl_kernel>(errcode_ret, CL_INVALID_PROGRAM_EXECUTABLE, nullptr);
  if (!name) return with_error<cl_kernel>(errcode_ret, CL_INVALID_VALUE, nullptr);
  const model::KernelInfo* info = p->built->program().kernel(name);
  // An autorun kernel runs by itself: the host has no handle on it (as with the SDK).
  if (!info || info->autorun)
    return with_error<cl_kernel>(errcode_ret, CL_INVALID_KERNEL_NAME, nullptr);
  return with_error(errcode_ret, CL_SUCCESS, make_kernel(p, *info));
}

cl_int CL_API_CALL create_kernels_in_program(cl_program p, cl_uint num_kernels, cl_kernel* kernels,
                                             cl_uint* num_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(p)) return CL_INVALID_PROGRAM;
  if (!p->built) return CL_INVALID_PROGRAM_EXECUTABLE;
  const std::vector<std::string> names = kernel_names(p);
  if (kernels && num_kernels < names.size()) return CL_INVALID_VALUE;
  if (kernels)
    for (size_t i = 0; i < names.size(); ++i)
      kernels[i] = make_kernel(p, *p->built->program().kernel(names[i]));
  if (num_ret) *num_ret = cl_uint(names.size());
  return CL_SUCCESS;
}

cl_int CL_API_CALL retain_kernel(cl_kernel k) {
  std::lock_guard lock(api_mutex());
  if (!alive(k)) return CL_INVALID_KERNEL;
  ++k->count.references;
  return CL_SUCCESS;
}

cl_int CL_API_CALL release_kernel(cl_kernel k) {
  std::lock_guard lock(api_mutex());
  if (!alive(k)) return CL_INVALID_KERNEL;
  if (--k->count.references > 0) return CL_SUCCESS;
  k->count.alive = false;
  --k->program->kernels_attached;
  release_program(k->program);
  return CL_SUCCESS;
}

cl_int CL_API_CALL set_kernel_arg(cl_kernel k, cl_uint index, size_t size, const void* value) {
  std::lock_guard lock(api_mutex());
  if (!alive(k)) return CL_INVALID_KERNEL;
  if (index >= k->args.size()) return CL_INVALID_ARG_INDEX;
  const model::KernelParam& param = k->info->params[index];
  _cl_kernel::Arg arg;
  arg.set = true;
  using Kind = model::KernelParam::Kind;
  switch (param.kind) {
    case Kind::global_pointer:
    case Kind::constant_pointer: {
      if (size != sizeof(cl_mem)) return CL_INVALID_ARG_SIZE;
      cl_mem m = value ? *static_cast<const cl_mem*>(value) : nullptr;
      if (m && (!alive(m) || m->pipe)) return CL_INVALID_MEM_OBJECT;
      if (m && m->context != k->program->context) return CL_INVALID_MEM_OBJECT;
      arg.arg.kind = KernelArg::Kind::buffer;
      arg.arg.name = param.name;
      arg.arg.element_bytes = std::max<uint64_t>(param.pointee_bytes, 1);
      if (m) {
        arg.arg.buffer = std::span<std::byte>(m->storage, m->size_bytes);
        arg.mem = m;  // not a reference (as in other implementations): released, it is gone
      }
      break;
    }
    case Kind::local_pointer:
      if (value) return CL_INVALID_ARG_VALUE;
      if (size == 0) return CL_INVALID_ARG_SIZE;
      arg.arg.kind = KernelArg::Kind::local_bytes;
      arg.arg.local_bytes = size;
      break;
    case Kind::scalar:
      if (!value) return CL_INVALID_ARG_VALUE;
      if (size != param.value_bytes) return CL_INVALID_ARG_SIZE;
      arg.arg.kind = KernelArg::Kind::value;
      arg.arg.value.assign(static_cast<const std::byte*>(value),
                           static_cast<const std::byte*>(value) + size);
      break;
    case Kind::pipe: {
      if (size != sizeof(cl_mem)) return CL_INVALID_ARG_SIZE;
      cl_mem m = value ? *static_cast<const cl_mem*>(value) : nullptr;
      if (!m || !alive(m) || !m->pipe || m->context != k->program->context)
        return CL_INVALID_MEM_OBJECT;
      // The SDK binds only host pipes from the host; a kernel-to-kernel pipe is a channel.
      const cl_mem_flags wanted =
          param.read_only_pipe ? CL_MEM_HOST_WRITE_ONLY : CL_MEM_HOST_READ_ONLY;
      if (!param.host_pipe || !(m->flags & wanted) ||
          m->pipe->packet_bytes != param.pointee_bytes) {
        fmt::print(stderr,
                   "threefold platform: {}: parameter {} ('{}', {}) takes a host pipe created "
                   "with {} and {}-byte packets\n",
                   k->info->name, index, param.name, param.type,
                   param.read_only_pipe ? "CL_MEM_HOST_WRITE_ONLY" : "CL_MEM_HOST_READ_ONLY",
                   param.pointee_bytes);
        return CL_INVALID_ARG_VALUE;
      }
      // A run's host pipes are told apart by name: each pipe object its own, the parameter's.
      if (m->pipe->stream_name.empty()) {
        static std::map<std::string, int> taken;
        const int n = taken[param.name]++;
        m->pipe->stream_name = n == 0 ? param.name : fmt::format("{}#{}", param.name, n + 1);
      }
      arg.arg.kind = KernelArg::Kind::host_pipe;
      arg.arg.name = m->pipe->stream_name;
      arg.mem = m;
      break;
    }
  }
  k->args[index] = std::move(arg);
  return CL_SUCCESS;
}

cl_int CL_API_CALL get_kernel_info(cl_kernel k, cl_kernel_info name, size_t size, void* value,
                                   size_t* size_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(k)) return CL_INVALID_KERNEL;
  switch (name) {
    case CL_KERNEL_FUNCTION_NAME:
      return answer_string(size, value, size_ret, k->info->name);
    case CL_KERNEL_NUM_ARGS:
      return answer_value<cl_uint>(size, value, size_ret, cl_uint(k->args.size()));
    case CL_KERNEL_REFERENCE_COUNT:
      return answer_value<cl_uint>(size, value, size_ret, k->count.references);
    case CL_KERNEL_CONTEXT:
      return answer_value<cl_context>(size, value, size_ret, k->program->context);
    case CL_KERNEL_PROGRAM:
      return answer_value<cl_program>(size, value, size_ret, k->program);
    case CL_KERNEL_ATTRIBUTES:
      return answer_string(size, value, size_ret, "");
    default:
      return CL_INVALID_VALUE;
  }
}

cl_int CL_API_CALL get_kernel_work_group_info(cl_kernel k, cl_device_id device,
                                              cl_kernel_work_group_info name, size_t size,
                                              void* value, size_t* size_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(k)) return CL_INVALID_KERNEL;
  if (device && !is_device(device)) return CL_INVALID_DEVICE;
  const model::KernelInfo& info = *k->info;
  switch (name) {
    case CL_KERNEL_WORK_GROUP_SIZE: {
      size_t most = info.single_work_item() ? 1 : info.max_work_group_size.value_or(256);
      if (info.reqd_work_group_size) {
        most = 1;
        for (uint64_t s : *info.reqd_work_group_size) most *= size_t(s);
      }
      return answer_value<size_t>(size, value, size_ret, most);
    }
    case CL_KERNEL_COMPILE_WORK_GROUP_SIZE: {
      size_t sizes[3] = {0, 0, 0};
      if (info.reqd_work_group_size)
        for (size_t d = 0; d < 3 && d < info.reqd_work_group_size->size(); ++d)
          sizes[d] = size_t((*info.reqd_work_group_size)[d]);
      return answer(size, value, size_ret, sizes, sizeof sizes);
    }
    case CL_KERNEL_PREFERRED_WORK_GROUP_SIZE_MULTIPLE:
      return answer_value<size_t>(size, value, size_ret, size_t(info.simd_work_items));
    case CL_KERNEL_LOCAL_MEM_SIZE:
    case CL_KERNEL_PRIVATE_MEM_SIZE:
      return answer_value<cl_ulong>(size, value, size_ret, 0);
    default:
      return CL_INVALID_VALUE;
  }
}

cl_int CL_API_CALL get_kernel_arg_info(cl_kernel k, cl_uint index, cl_kernel_arg_info name,
                                       size_t size, void* value, size_t* size_ret) {
  std::lock_guard lock(api_mutex());
  if (!alive(k)) return CL_INVALID_KERNEL;
  if (index >= k->args.size()) return CL_INVALID_ARG_INDEX;
  const model::KernelParam& param = k->info->params[index];
  using Kind = model::KernelParam::Kind;
  switch (name) {
    case CL_KERNEL_ARG_NAME:
      return answer_string(size, value, size_ret, param.name);
    case CL_KERNEL_ARG_TYPE_NAME:
      return answer_string(size, value, size_ret,
                           param.pointee_type.empty() ? param.type : param.pointee_type + "*");
    case CL_KERNEL_ARG_ADDRESS_QUALIFIER:
      return answer_value<cl_kernel_arg_address_qualifier>(
          size, value, size_ret,
          param.kind == Kind::global_pointer || param.kind == Kind::pipe
              ? CL_KERNEL_ARG_ADDRESS_GLOBAL  // OpenCL 2.0: a pipe is a global memory object
          : param.kind == Kind::constant_pointer ? CL_KERNEL_ARG_ADDRESS_CONSTANT
          : param.kind == Kind::local_pointer    ? CL_KERNEL_ARG_ADDRESS_LOCAL
                                                 : CL_KERNEL_ARG_ADDRESS_PRIVATE);
    case CL_KERNEL_ARG_ACCESS_QUALIFIER:
      return answer_value<cl_kernel_arg_access_qualifier>(size, value, size_ret,
                                                          CL_KERNEL_ARG_ACCESS_NONE);
    case CL_KERNEL_ARG_TYPE_QUALIFIER: {
      cl_kernel_arg_type_qualifier q = CL_KERNEL_ARG_TYPE_NONE;
      if (param.type.find("const") != std::string::npos) q |= CL_KERNEL_ARG_TYPE_CONST;
      if (param.type.find("restrict") != std::string::npos) q |= CL_KERNEL_ARG_TYPE_RESTRICT;
      if (param.type.find("volatile") != std::string::npos) q |= CL_KERNEL_ARG_TYPE_VOLATILE;
      if (param.kind == Kind::pipe) q |= CL_KERNEL_ARG_TYPE_PIPE;
      return answer_value<cl_kernel_arg_type_qualifier>(size, value, size_ret, q);
    }
    default:
      return CL_INVALID_VALUE;
  }
}

}  // namespace

void install_program_api(cl_icd_dispatch& t) {
  t.clCreateProgramWithSource = create_program_with_source;
  t.clCreateProgramWithBinary = create_program_with_binary;
  t.clRetainProgram = retain_program;
  t.clReleaseProgram = release_program_api;
  t.clBuildProgram = build_program;
  t.clGetProgramInfo = get_program_info;
  t.clGetProgramBuildInfo = get_program_build_info;
  t.clCreateKernel = create_kernel;
  t.clCreateKernelsInProgram = create_kernels_in_program;
  t.clRetainKernel = retain_kernel;
  t.clReleaseKernel = release_kernel;
  t.clSetKernelArg = set_kernel_arg;
  t.clGetKernelInfo = get_kernel_info;
  t.clGetKernelWorkGroupInfo = get_kernel_work_group_info;
  t.clGetKernelArgInfo = get_kernel_arg_info;
}

}  // namespace threefold::platform
