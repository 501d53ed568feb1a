#include "platform/cl_objects.hpp"

#include <cstring>
#include <mutex>
#include <unordered_map>

#include "platform/platform_lock.hpp"
#include "platform/platform_settings.hpp"

namespace threefold::platform {
namespace {

// Never destroyed: the objects stay reachable (and valid handles) until the process ends, also
// for the leak checker, which looks after the static destructors have run.
std::unordered_map<const void*, ObjectKind>& registry() {
  static auto& objects = *new std::unordered_map<const void*, ObjectKind>();
  return objects;
}

struct Devices {
  _cl_platform_id platform{};
  _cl_device_id golden{}, model{};
  std::vector<cl_device_id> ordered;
  Devices() {
    platform.dispatch = dispatch_table();
    golden = {dispatch_table(), DeviceKind::golden};
    model = {dispatch_table(), DeviceKind::model};
    for (const std::string& name : settings().devices)
      ordered.push_back(name == "golden" ? &golden : &model);
  }
};

Devices& devices() {
  static Devices d;
  return d;
}

}  // namespace

void register_object(void* object, ObjectKind kind) { registry()[object] = kind; }

bool is_object(const void* object, ObjectKind kind) {
  const auto it = registry().find(object);
  return it != registry().end() && it->second == kind;
}

cl_platform_id the_platform() { return &devices().platform; }
const std::vector<cl_device_id>& the_devices() { return devices().ordered; }
bool is_device(const void* device) {
  return device == &devices().golden || device == &devices().model;
}

cl_int answer(size_t size, void* value, size_t* size_ret, const void* data, size_t data_bytes) {
  if (value) {
    if (size < data_bytes) return CL_INVALID_VALUE;
    std::memcpy(value, data, data_bytes);
  }
  if (size_ret) *size_ret = data_bytes;
  return CL_SUCCESS;
}

cl_int answer_string(size_t size, void* value, size_t* size_ret, const std::string& text) {
  return answer(size, value, size_ret, text.c_str(), text.size() + 1);
}

void retain_context(cl_context c) { ++c->count.references; }

void release_context(cl_context c) {
  if (--c->count.references > 0) return;
  c->count.alive = false;
  // The sessions stay (a release can come from inside one of their steps); each reports once.
  for (auto& [device, session] : c->sessions) session->finish_report();
}

namespace {

void free_mem(cl_mem m) {
  // Destructor callbacks run in the reverse order of their registration (OpenCL 1.1, 5.4.1).
  for (auto it = m->destructor_callbacks.rbegin(); it != m->destructor_callbacks.rend(); ++it)
    it->first(m, it->second);
  m->owned.reset();
  m->storage = nullptr;
  release_context(m->context);
}

}  // namespace

// A buffer the host has released is gone for the API at once (a later call with it gets
// CL_INVALID_MEM_OBJECT); its memory stays until the commands that use it have run.
void release_mem(cl_mem m) {
  if (--m->count.references > 0) return;
  m->count.alive = false;
  if (m->holds == 0) free_mem(m);
}

void hold_mem(cl_mem m) { ++m->holds; }

void drop_mem(cl_mem m) {
  if (--m->holds == 0 && !m->count.alive) free_mem(m);
}

void release_event(cl_event e) {
  if (--e->count.references > 0) return;
  e->count.alive = false;
  release_context(e->context);
}

}  // namespace threefold::platform

threefold::platform::DeviceSession& _cl_context::session(cl_device_id device) {
  auto& s = sessions[device];
  if (!s)
    s = std::make_unique<threefold::platform::DeviceSession>(device->kind,
                                                             "the host program's context");
  return *s;
}

namespace threefold::platform {

std::recursive_mutex& api_mutex() {
  static std::recursive_mutex mutex;
  return mutex;
}

std::vector<cl_context>& live_contexts() {
  static auto& contexts = *new std::vector<cl_context>();  // never destroyed, as the registry
  return contexts;
}

}  // namespace threefold::platform
