#pragma once
// The pocl build of a user's kernel file behind the launch seam: the unmodified file compiled by
// PoCL at run time between a prelude and a generated epilogue (sdk_pocl_source.hpp), its
// channels and host pipes as rings in shared virtual memory (sdk_pocl_rings.hpp).
//
// - Every launch goes on the command queue of its testbench queue, every autorun kernel (a
//   wrapper calling it again each time it returns) on one of its own, so kernels that talk
//   through rings spin together. PoCL runs a work-group per worker thread, so the run asks for
//   one thread per work-group that may spin at once, plus one (POCL_MAX_PTHREAD_COUNT, read
//   once per process: a platform already started with fewer threads is an error saying so).
// - A single-work-item kernel with num_compute_units(X, Y, Z) is enqueued as X x Y x Z
//   work-groups of one work-item; get_compute_id() is the work-group id (such a kernel may not
//   also ask for its global id, group id or sizes, which golden answers as one work-item's).
// - Host pipes and io channels: the host fills their rings before the kernels start and drains
//   them after they end. A ring holds max(depth, 4096) values, a host pipe's at least its
//   stream, and blocks when full: blocking only delays, so results are golden's.
// - The run ends when every launch has finished and every autorun kernel waits on an empty
//   ring (seen twice, with no ring operation in between); the host then sets the stop flag, the
//   waiting reads return and the wrappers exit. Every live kernel waiting on a ring that cannot
//   serve it (seen the same way) is a deadlock (runtime::DeadlockError), naming each blocked
//   operation's function, channel and line. Past the timeout the run stops the same way and
//   throws runtime::TimeoutError naming what was still running.
#include <chrono>
#include <memory>

#include "backends/kernel_backend.hpp"
#include "frontend/sdk_frontend.hpp"

namespace threefold {

std::unique_ptr<KernelBackend> make_sdk_pocl_backend(const model::SdkSource& source,
                                                     std::chrono::milliseconds timeout);

}  // namespace threefold
