#pragma once
// NDRange execution for the native builds of users' kernels (DESIGN 7): the kernel's function
// runs once per work-item, work-group after work-group, on the calling thread. A kernel that
// calls barrier() runs each work-item of a group as a fiber (ucontext) with its own stack: a
// barrier switches to the next work-item, and the group goes on past the barrier once every
// work-item has reached it. A kernel without barriers runs its work-items one after another
// with no fibers at all. Work-groups of one launch run one after another (they share the
// kernel's __local variables, which are program-scope storage in the native code).
//
// The native code asks for its ids through two C entry points (the golden shim forwards the
// OpenCL work-item functions and barrier() to them):
//
//   extern "C" uint64_t tf_rt_work_item(int query, unsigned dimension);
//   extern "C" void tf_rt_barrier(unsigned flags);
//
// Exceptions thrown inside a work-item (a channel runtime ending a deadlocked kernel, an
// out-of-bounds report) leave the fiber, end the launch and are rethrown from run_work_items.
// The fibers that did not throw are abandoned where they stand (at a barrier): their stacks are
// unmapped without running the destructors of whatever is on them, which is fine for C kernels.
//
// One launch at a time per thread: run_work_items and run_single_work_item throw
// std::logic_error when called from inside a work-item of the same thread. Launches on
// different threads are independent.
//
// A barrier not reached by every work-item of a group is a WorkItemError the moment it shows,
// naming the work-item by its flat index in the group (local dimension 0 fastest) and the
// barrier by its ordinal in the group's run (from 1), e.g.
//   "work-group (1,0,0): work-item 3 returned while 3 work-items wait at barrier 2"
//   "work-group (0,0,0): work-item 1 reached barrier 1 after 1 work-item returned".
// barrier() in a launch with uses_barriers false is a WorkItemError unless its work-groups have
// one work-item (then barrier() does nothing, as it does outside any launch).
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

extern "C" uint64_t tf_rt_work_item(int query, unsigned dimension);
extern "C" void tf_rt_barrier(unsigned flags);

namespace threefold::runtime {

// Values of tf_rt_work_item's `query`.
enum class WorkItemQuery : int {
  global_id = 0,
  local_id = 1,
  group_id = 2,
  global_size = 3,
  local_size = 4,
  num_groups = 5,
  global_offset = 6,
  work_dim = 7,  // dimension ignored
};

struct NdRange {
  unsigned dimensions = 1;              // 1..3
  uint64_t global_size[3] = {1, 1, 1};  // each a multiple of local_size
  uint64_t local_size[3] = {1, 1, 1};
  uint64_t global_offset[3] = {0, 0, 0};
  uint64_t work_items() const;
  uint64_t work_group_items() const;
};

// The local size of a dimension when the host gives none: the whole range as one work-group up
// to 256 work-items, else the largest power of two up to 64 that divides it.
uint64_t default_local_size(uint64_t global_size);

// A barrier that not every work-item of the group reached (one returned while others wait), or
// a work-group too large for the fibers' stacks.
class WorkItemError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct WorkItemOptions {
  bool uses_barriers = false;             // the kernel (or anything it calls) calls barrier()
  size_t fiber_stack_bytes = 256 * 1024;  // rounded up to pages, at least 16 KiB; guard page below
  // This call's share of the work-groups: those whose flat index (dimension 0 fastest) is
  // first_group modulo group_stride (a compute unit's share: its id modulo the unit count).
  uint64_t first_group = 0;
  uint64_t group_stride = 1;
  std::function<void(uint64_t flat_group)> on_group;  // before each work-group of the share
};

// Runs `item` once per work-item of `range`, with tf_rt_work_item answering for the current one
// (on this thread; other threads may run other launches at the same time). Throws
// std::invalid_argument for a bad range (sizes 0, global not a multiple of local, dimensions out
// of 1..3), WorkItemError as above, or what a work-item threw.
void run_work_items(const NdRange& range, const WorkItemOptions& options,
                    const std::function<void()>& item);

// A single-work-item kernel (task): ids 0, sizes 1, work_dim 1, on this thread.
void run_single_work_item(const std::function<void()>& item);

}  // namespace threefold::runtime
