#include "runtime/work_item_executor.hpp"

#include <fmt/format.h>

#include <sys/mman.h>
#include <ucontext.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <vector>

// Design notes.
//
// All state is thread_local: the calling thread's current launch (ItemState) and, for a kernel
// with barriers, its fibers. The fibers of a launch all run on the thread that called
// run_work_items, so thread_local stays valid inside them.
//
// Without barriers the work-items are plain calls in nested loops: the loop writes the ids into
// the ItemState that tf_rt_work_item reads; nothing is allocated per work-item or per group.
//
// With barriers, one fiber per work-item of a group. Their stacks are mapped once per launch (one
// mapping: a PROT_NONE guard page below every stack) and reused by every group; the contexts
// (getcontext/makecontext) are set up again at the start of every group. The scheduler is the
// calling thread's own context: it runs the runnable fibers in order of their flat local index;
// each runs until it calls barrier() or returns. After such a pass either every work-item waits
// at the barrier (all become runnable again: the next pass) or every one has returned (the group
// is done); a mix is reported the moment it appears.
//
// A work-item's exception never unwinds past the fiber's entry function: it is caught there
// (catch (...)), kept as an exception_ptr, and the fiber switches back to the scheduler for
// good. The scheduler abandons the group and the launch and rethrows it. The abandoned fibers
// (the one that threw, and any waiting at a barrier) are never resumed: their stacks are unmapped
// with whatever frames they hold, and no destructor of an object on them runs. That is fine for
// the kernels this serves (C code), and for the std::function, which the fibers only reference.
namespace threefold::runtime {

uint64_t default_local_size(uint64_t global_size) {
  if (global_size <= 256) return global_size;
  for (uint64_t local = 64; local > 1; local /= 2)
    if (global_size % local == 0) return local;
  return 1;
}

namespace {

struct FiberRun;

// What tf_rt_work_item answers from. Dimensions >= the range's hold sizes 1 and offsets 0, so
// queries of any dimension < 3 read the arrays directly.
struct ItemState {
  unsigned work_dim = 1;
  uint64_t global_size[3] = {1, 1, 1};
  uint64_t local_size[3] = {1, 1, 1};
  uint64_t num_groups[3] = {1, 1, 1};
  uint64_t global_offset[3] = {0, 0, 0};
  uint64_t group_id[3] = {0, 0, 0};
  uint64_t local_id[3] = {0, 0, 0};
  uint64_t group_items = 1;
  FiberRun* fibers = nullptr;  // set while the work-items run as fibers
};

const ItemState single_item_state{};
thread_local ItemState* tls_state = nullptr;

// Clears tls_state when the launch ends, however it ends.
struct ActiveState {
  explicit ActiveState(ItemState& state) {
    if (tls_state != nullptr)
      throw std::logic_error(
          "run_work_items: called from inside a work-item on the same thread (not re-entrant)");
    tls_state = &state;
  }
  ~ActiveState() { tls_state = nullptr; }
  ActiveState(const ActiveState&) = delete;
  ActiveState& operator=(const ActiveState&) = delete;
};

std::string work_items_text(uint64_t n) {
  return fmt::format("{} work-item{}", n, n == 1 ? "" : "s");
}

void validate(const NdRange& range) {
  if (range.dimensions < 1 || range.dimensions > 3)
    throw std::invalid_argument(fmt::format("NDRange: {} dimensions, not 1..3", range.dimensions));
  uint64_t total = 1;
  for (unsigned d = 0; d < range.dimensions; ++d) {
    const uint64_t global = range.global_size[d];
    const uint64_t local = range.local_size[d];
    if (global == 0)
      throw std::invalid_argument(fmt::format("NDRange: global size 0 in dimension {}", d));
    if (local == 0)
      throw std::invalid_argument(fmt::format("NDRange: local size 0 in dimension {}", d));
    if (global % local != 0)
      throw std::invalid_argument(
          fmt::format("NDRange: global size {} in dimension {} is not a multiple of local size {}",
                      global, d, local));
    if (__builtin_mul_overflow(total, global, &total))
      throw std::invalid_argument("NDRange: more than 2^64 work-items");
  }
}

// ---- fibers ---------------------------------------------------------------------------------

// One mapping for the stacks of all fibers of a launch: [guard][stack 0][guard][stack 1]...
// Stacks grow down, so each one overflows into the PROT_NONE page below it.
class FiberStacks {
 public:
  FiberStacks(size_t count, size_t requested_bytes) {
    const size_t page = static_cast<size_t>(sysconf(_SC_PAGESIZE));
    size_t bytes = requested_bytes < min_stack_bytes ? min_stack_bytes : requested_bytes;
    if (bytes > SIZE_MAX / 2)
      throw WorkItemError(
          fmt::format("fiber stacks of {} bytes: more than the address space", requested_bytes));
    bytes = (bytes + page - 1) / page * page;
    stack_bytes_ = bytes;
    stride_ = bytes + page;
    size_t total = 0;
    if (__builtin_mul_overflow(stride_, count, &total))
      throw WorkItemError(too_large(count, "more than the address space"));
    void* base = mmap(nullptr, total, PROT_READ | PROT_WRITE,
                      MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE | MAP_STACK, -1, 0);
    if (base == MAP_FAILED) throw WorkItemError(too_large(count, std::strerror(errno)));
    base_ = static_cast<char*>(base);
    bytes_ = total;
    for (size_t i = 0; i < count; ++i) {
      if (mprotect(base_ + i * stride_, page, PROT_NONE) != 0) {
        const int error = errno;
        munmap(base_, bytes_);
        throw WorkItemError(too_large(count, std::strerror(error)));
      }
    }
  }
  ~FiberStacks() { munmap(base_, bytes_); }
  FiberStacks(const FiberStacks&) = delete;
  FiberStacks& operator=(const FiberStacks&) = delete;

  void* stack(size_t i) const { return base_ + i * stride_ + (stride_ - stack_bytes_); }
  size_t stack_bytes() const { return stack_bytes_; }

  static constexpr size_t min_stack_bytes = 16 * 1024;

 private:
  std::string too_large(size_t count, const char* why) const {
    return fmt::format("work-group of {}: cannot map their fiber stacks of {} bytes each: {}",
                       work_items_text(count), stack_bytes_, why);
  }

  char* base_ = nullptr;
  size_t bytes_ = 0;
  size_t stack_bytes_ = 0;
  size_t stride_ = 0;
};

enum class FiberStatus : unsigned char { runnable, at_barrier, returned };

struct Fiber {
  ucontext_t context;
  FiberRun* run = nullptr;
  uint64_t index = 0;  // flat local index: local dimension 0 fastest
  uint64_t local_id[3] = {0, 0, 0};
  FiberStatus status = FiberStatus::runnable;
};

struct FiberRun {
  ucontext_t scheduler;
  const std::function<void()>* item = nullptr;
  Fiber* current = nullptr;
  std::exception_ptr error;
};

// The fiber's entry: makecontext passes ints, so the Fiber's address comes in two halves.
void fiber_entry(int high, int low) {
  const uintptr_t address = (static_cast<uintptr_t>(static_cast<uint32_t>(high)) << 32) |
                            static_cast<uintptr_t>(static_cast<uint32_t>(low));
  Fiber* fiber = reinterpret_cast<Fiber*>(address);
  FiberRun* run = fiber->run;
  try {
    (*run->item)();
  } catch (...) {
    run->error = std::current_exception();
  }
  fiber->status = FiberStatus::returned;
  swapcontext(&fiber->context, &run->scheduler);
  std::abort();  // never resumed: a returned fiber is not runnable
}

void switch_to(FiberRun& run, Fiber& fiber, ItemState& state) {
  run.current = &fiber;
  for (int d = 0; d < 3; ++d) state.local_id[d] = fiber.local_id[d];
  if (swapcontext(&run.scheduler, &fiber.context) != 0)
    throw WorkItemError(fmt::format("swapcontext failed: {}", std::strerror(errno)));
  run.current = nullptr;
}

std::string group_text(const ItemState& state) {
  return fmt::format("work-group ({},{},{})", state.group_id[0], state.group_id[1],
                     state.group_id[2]);
}

// A fresh context for `fiber`, starting in fiber_entry. Kept out of the scheduler's loops:
// getcontext is returns_twice (it never does here: the context is only entered after makecontext).
[[gnu::noinline]] void prepare_fiber(Fiber& fiber, void* stack, size_t stack_bytes) {
  if (getcontext(&fiber.context) != 0)
    throw WorkItemError(fmt::format("getcontext failed: {}", std::strerror(errno)));
  fiber.context.uc_stack.ss_sp = stack;
  fiber.context.uc_stack.ss_size = stack_bytes;
  fiber.context.uc_link = nullptr;  // fiber_entry never returns
  fiber.status = FiberStatus::runnable;
  const auto address = reinterpret_cast<uintptr_t>(&fiber);
  makecontext(&fiber.context, reinterpret_cast<void (*)()>(&fiber_entry), 2,
              static_cast<int>(static_cast<uint32_t>(address >> 32)),
              static_cast<int>(static_cast<uint32_t>(address)));
}

// Runs the fibers of the current group (state.group_id) to their end.
void run_group(FiberRun& run, std::vector<Fiber>& fibers, const FiberStacks& stacks,
               ItemState& state) {
  for (size_t i = 0; i < fibers.size(); ++i)
    prepare_fiber(fibers[i], stacks.stack(i), stacks.stack_bytes());
  uint64_t barrier = 1;  // the barrier the waiting work-items wait at, counted from 1
  for (;;) {
    uint64_t waiting = 0;
    uint64_t returned = 0;
    for (Fiber& fiber : fibers) {
      switch_to(run, fiber, state);
      if (run.error) std::rethrow_exception(run.error);
      if (fiber.status == FiberStatus::returned) {
        if (waiting > 0)
          throw WorkItemError(fmt::format("{}: work-item {} returned while {} wait{} at barrier {}",
                                          group_text(state), fiber.index, work_items_text(waiting),
                                          waiting == 1 ? "s" : "", barrier));
        ++returned;
      } else {
        if (returned > 0)
          throw WorkItemError(fmt::format("{}: work-item {} reached barrier {} after {} returned",
                                          group_text(state), fiber.index, barrier,
                                          work_items_text(returned)));
        ++waiting;
      }
    }
    if (returned > 0) return;  // every one returned
    for (Fiber& fiber : fibers) fiber.status = FiberStatus::runnable;
    ++barrier;
  }
}

// The work-groups of this share (flat index, dimension 0 fastest) in order.
template <typename Body>
void for_each_group(ItemState& state, const WorkItemOptions& options, const Body& body) {
  uint64_t* const group = state.group_id;
  uint64_t flat = 0;
  for (group[2] = 0; group[2] < state.num_groups[2]; ++group[2])
    for (group[1] = 0; group[1] < state.num_groups[1]; ++group[1])
      for (group[0] = 0; group[0] < state.num_groups[0]; ++group[0], ++flat) {
        if (flat % options.group_stride != options.first_group) continue;
        if (options.on_group) options.on_group(flat);
        body();
      }
}

void run_with_fibers(ItemState& state, const WorkItemOptions& options,
                     const std::function<void()>& item) {
  const size_t count = static_cast<size_t>(state.group_items);
  FiberStacks stacks(count, options.fiber_stack_bytes);
  std::vector<Fiber> fibers(count);
  FiberRun run;
  run.item = &item;
  for (size_t i = 0; i < count; ++i) {
    Fiber& fiber = fibers[i];
    fiber.run = &run;
    fiber.index = i;
    fiber.local_id[0] = i % state.local_size[0];
    fiber.local_id[1] = i / state.local_size[0] % state.local_size[1];
    fiber.local_id[2] = i / (state.local_size[0] * state.local_size[1]);
  }
  state.fibers = &run;
  for_each_group(state, options, [&] { run_group(run, fibers, stacks, state); });
}

void run_plain(ItemState& state, const WorkItemOptions& options,
               const std::function<void()>& item) {
  uint64_t* const local = state.local_id;
  for_each_group(state, options, [&] {
    for (local[2] = 0; local[2] < state.local_size[2]; ++local[2])
      for (local[1] = 0; local[1] < state.local_size[1]; ++local[1])
        for (local[0] = 0; local[0] < state.local_size[0]; ++local[0]) item();
  });
}

}  // namespace

uint64_t NdRange::work_items() const {
  uint64_t n = 1;
  for (unsigned d = 0; d < dimensions && d < 3; ++d) n *= global_size[d];
  return n;
}

uint64_t NdRange::work_group_items() const {
  uint64_t n = 1;
  for (unsigned d = 0; d < dimensions && d < 3; ++d) n *= local_size[d];
  return n;
}

void run_work_items(const NdRange& range, const WorkItemOptions& options,
                    const std::function<void()>& item) {
  validate(range);
  if (options.group_stride == 0 || options.first_group >= options.group_stride)
    throw std::invalid_argument("run_work_items: a share of the work-groups outside the stride");
  ItemState state;
  state.work_dim = range.dimensions;
  for (unsigned d = 0; d < range.dimensions; ++d) {
    state.global_size[d] = range.global_size[d];
    state.local_size[d] = range.local_size[d];
    state.num_groups[d] = range.global_size[d] / range.local_size[d];
    state.global_offset[d] = range.global_offset[d];
  }
  state.group_items = range.work_group_items();
  ActiveState active(state);
  if (options.uses_barriers && state.group_items > 1)
    run_with_fibers(state, options, item);
  else
    run_plain(state, options, item);
}

void run_single_work_item(const std::function<void()>& item) {
  ItemState state;
  ActiveState active(state);
  item();
}

}  // namespace threefold::runtime

using threefold::runtime::WorkItemQuery;

extern "C" uint64_t tf_rt_work_item(int query, unsigned dimension) {
  using namespace threefold::runtime;
  const ItemState& s = tls_state != nullptr ? *tls_state : single_item_state;
  const auto q = static_cast<WorkItemQuery>(query);
  if (q == WorkItemQuery::work_dim) return s.work_dim;
  if (query < 0 || query > static_cast<int>(WorkItemQuery::work_dim))
    throw WorkItemError(fmt::format("tf_rt_work_item: unknown query {}", query));
  if (dimension >= 3)
    return q == WorkItemQuery::global_size || q == WorkItemQuery::local_size ||
                   q == WorkItemQuery::num_groups
               ? 1
               : 0;
  const unsigned d = dimension;
  switch (q) {
    case WorkItemQuery::global_id:
      return s.group_id[d] * s.local_size[d] + s.local_id[d] + s.global_offset[d];
    case WorkItemQuery::local_id:
      return s.local_id[d];
    case WorkItemQuery::group_id:
      return s.group_id[d];
    case WorkItemQuery::global_size:
      return s.global_size[d];
    case WorkItemQuery::local_size:
      return s.local_size[d];
    case WorkItemQuery::num_groups:
      return s.num_groups[d];
    case WorkItemQuery::global_offset:
      return s.global_offset[d];
    case WorkItemQuery::work_dim:
      break;
  }
  return s.work_dim;
}

extern "C" void tf_rt_barrier(unsigned /*flags*/) {
  using namespace threefold::runtime;
  ItemState* s = tls_state;
  if (s == nullptr || s->group_items == 1) return;  // one work-item: nothing to wait for
  FiberRun* run = s->fibers;
  if (run == nullptr || run->current == nullptr)
    throw WorkItemError("barrier() in a kernel run without fibers");
  Fiber* fiber = run->current;
  fiber->status = FiberStatus::at_barrier;
  if (swapcontext(&fiber->context, &run->scheduler) != 0)
    throw WorkItemError(fmt::format("swapcontext failed: {}", std::strerror(errno)));
  // Resumed by the scheduler: every work-item of the group reached this barrier.
}
