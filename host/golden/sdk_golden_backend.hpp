#pragma once
// The golden build of a user's kernel file behind the launch seam: the front end's IR compiled
// natively without threefold's HLS transformations (model/native/sdk_native_build.hpp), kernels
// as threads on unbounded FIFOs (runtime/thread_runtime.hpp), NDRange work-items one after
// another or as fibers when they use barriers (runtime/work_item_executor.hpp).
#include <chrono>
#include <memory>

#include "backends/kernel_backend.hpp"
#include "frontend/sdk_frontend.hpp"

namespace threefold::model {
struct SdkNative;
}

namespace threefold {

// `build` is golden (the reference) or ir (the HLS-transformed IR, untimed).
std::unique_ptr<KernelBackend> make_sdk_thread_backend(const model::SdkSource& source, bool ir,
                                                       std::chrono::milliseconds timeout);
// One golden or ir build shared by many runs (a host program's runs on the threefold platform).
std::unique_ptr<KernelBackend> make_sdk_thread_backend(
    std::shared_ptr<const model::SdkNative> native, std::chrono::milliseconds timeout);

}  // namespace threefold
