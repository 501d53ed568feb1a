// The NDRange executor, driven the way native kernel code drives it: work-items ask for their ids
// through tf_rt_work_item and synchronise through tf_rt_barrier. Shared arrays declared outside
// the work-item lambdas stand for a kernel's __local variables (program-scope storage in the
// native build).
#include "runtime/work_item_executor.hpp"

#include <gtest/gtest.h>

#include <array>
#include <barrier>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace threefold::runtime {
namespace {

uint64_t query(WorkItemQuery q, unsigned dimension = 0) {
  return tf_rt_work_item(static_cast<int>(q), dimension);
}

// Everything a work-item can ask about one dimension.
struct Ids {
  uint64_t global_id, local_id, group_id, global_size, local_size, num_groups, global_offset;
  bool operator==(const Ids&) const = default;
};

Ids ids(unsigned d) {
  return {query(WorkItemQuery::global_id, d),    query(WorkItemQuery::local_id, d),
          query(WorkItemQuery::group_id, d),     query(WorkItemQuery::global_size, d),
          query(WorkItemQuery::local_size, d),   query(WorkItemQuery::num_groups, d),
          query(WorkItemQuery::global_offset, d)};
}

// One work-item's view: work_dim and dimensions 0..3 (3 is past OpenCL's last one).
struct Seen {
  uint64_t work_dim;
  std::array<Ids, 4> dims;
  bool operator==(const Seen&) const = default;
};

Seen seen() { return {query(WorkItemQuery::work_dim), {ids(0), ids(1), ids(2), ids(3)}}; }

std::ostream& operator<<(std::ostream& out, const Seen& s) {
  out << "work_dim " << s.work_dim;
  for (const Ids& i : s.dims)
    out << " [gid " << i.global_id << " lid " << i.local_id << " grp " << i.group_id << " gsz "
        << i.global_size << " lsz " << i.local_size << " ngr " << i.num_groups << " off "
        << i.global_offset << "]";
  return out;
}

constexpr Ids unused_dimension{0, 0, 0, 1, 1, 1, 0};

std::vector<Seen> record(const NdRange& range, bool uses_barriers) {
  std::vector<Seen> out;
  WorkItemOptions options;
  options.uses_barriers = uses_barriers;
  options.fiber_stack_bytes = 64 * 1024;
  run_work_items(range, options, [&] { out.push_back(seen()); });
  return out;
}

// Both executors (plain loops and fibers) must show the same ids in the same order.
class WorkItemIds : public ::testing::TestWithParam<bool> {};

TEST_P(WorkItemIds, OneDimensionWithOffset) {
  NdRange range;
  range.dimensions = 1;
  range.global_size[0] = 6;
  range.local_size[0] = 3;
  range.global_offset[0] = 10;
  // Entries past `dimensions` are ignored, as OpenCL ignores them.
  range.global_size[1] = 7;
  range.local_size[1] = 2;
  range.global_offset[1] = 5;
  std::vector<Seen> expected;
  const uint64_t order[6][3] = {{10, 0, 0}, {11, 1, 0}, {12, 2, 0},
                                {13, 0, 1}, {14, 1, 1}, {15, 2, 1}};
  for (const auto& o : order)
    expected.push_back({1,
                        {Ids{o[0], o[1], o[2], 6, 3, 2, 10}, unused_dimension, unused_dimension,
                         unused_dimension}});
  EXPECT_EQ(record(range, GetParam()), expected);
}

TEST_P(WorkItemIds, TwoDimensionsWithOffsets) {
  NdRange range;
  range.dimensions = 2;
  range.global_size[0] = 4;
  range.global_size[1] = 6;
  range.local_size[0] = 2;
  range.local_size[1] = 3;
  range.global_offset[0] = 100;
  range.global_offset[1] = 200;
  // Groups in order with dimension 0 fastest; inside each, local dimension 0 fastest.
  std::vector<Seen> expected;
  for (uint64_t g1 = 0; g1 < 2; ++g1)
    for (uint64_t g0 = 0; g0 < 2; ++g0)
      for (uint64_t l1 = 0; l1 < 3; ++l1)
        for (uint64_t l0 = 0; l0 < 2; ++l0)
          expected.push_back(
              {2,
               {Ids{100 + g0 * 2 + l0, l0, g0, 4, 2, 2, 100},
                Ids{200 + g1 * 3 + l1, l1, g1, 6, 3, 2, 200}, unused_dimension, unused_dimension}});
  const std::vector<Seen> got = record(range, GetParam());
  EXPECT_EQ(got, expected);
  // The first few spelled out, in case the loops above mirror a mistake.
  ASSERT_GE(got.size(), 3u);
  EXPECT_EQ(got[1].dims[0].global_id, 101u);
  EXPECT_EQ(got[2].dims[0].global_id, 100u);
  EXPECT_EQ(got[2].dims[1].global_id, 201u);
  EXPECT_EQ(got[6].dims[0].global_id, 102u);  // second group along dimension 0
  EXPECT_EQ(got[6].dims[1].global_id, 200u);
}

TEST_P(WorkItemIds, ThreeDimensionsWithOffsets) {
  NdRange range;
  range.dimensions = 3;
  range.global_size[0] = 2;
  range.global_size[1] = 4;
  range.global_size[2] = 3;
  range.local_size[0] = 1;
  range.local_size[1] = 2;
  range.local_size[2] = 3;
  range.global_offset[0] = 1;
  range.global_offset[1] = 2;
  range.global_offset[2] = 3;
  std::vector<Seen> expected;
  for (uint64_t g1 = 0; g1 < 2; ++g1)
    for (uint64_t g0 = 0; g0 < 2; ++g0)
      for (uint64_t l2 = 0; l2 < 3; ++l2)
        for (uint64_t l1 = 0; l1 < 2; ++l1)
          expected.push_back(
              {3,
               {Ids{1 + g0, 0, g0, 2, 1, 2, 1}, Ids{2 + g1 * 2 + l1, l1, g1, 4, 2, 2, 2},
                Ids{3 + l2, l2, 0, 3, 3, 1, 3}, unused_dimension}});
  const std::vector<Seen> got = record(range, GetParam());
  EXPECT_EQ(got, expected);
  ASSERT_EQ(got.size(), 24u);
  EXPECT_EQ(got[1].dims[1].global_id, 3u);  // local dimension 1 before 2
  EXPECT_EQ(got[2].dims[2].global_id, 4u);
  EXPECT_EQ(got[6].dims[0].global_id, 2u);  // then the next group along dimension 0
}

INSTANTIATE_TEST_SUITE_P(Executors, WorkItemIds, ::testing::Values(false, true),
                         [](const auto& p) { return p.param ? "Fibers" : "Plain"; });

const Seen single{1, {unused_dimension, unused_dimension, unused_dimension, unused_dimension}};

TEST(WorkItemExecutor, OutsideAnyRunIsOneWorkItem) {
  EXPECT_EQ(seen(), single);
  tf_rt_barrier(1);  // nothing to wait for
  NdRange range;
  range.global_size[0] = 4;
  range.local_size[0] = 2;
  range.global_offset[0] = 9;
  run_work_items(range, {}, [] {});
  EXPECT_EQ(seen(), single);  // restored after a run
}

TEST(WorkItemExecutor, SingleWorkItem) {
  std::vector<Seen> got;
  run_single_work_item([&] {
    tf_rt_barrier(1);
    got.push_back(seen());
  });
  EXPECT_EQ(got, std::vector<Seen>{single});
  EXPECT_EQ(seen(), single);
  EXPECT_THROW(run_single_work_item([] { throw std::runtime_error("task"); }), std::runtime_error);
  EXPECT_EQ(seen(), single);
}

TEST(WorkItemExecutor, NdRangeCounts) {
  NdRange range;
  range.dimensions = 2;
  range.global_size[0] = 8;
  range.global_size[1] = 3;
  range.global_size[2] = 5;  // ignored
  range.local_size[0] = 4;
  range.local_size[1] = 3;
  range.local_size[2] = 5;  // ignored
  EXPECT_EQ(range.work_items(), 24u);
  EXPECT_EQ(range.work_group_items(), 12u);
}

// Each work-item writes its slot of a __local array, waits, then reads its right neighbour's.
// Run one after another without a barrier, work-item 0 would read slot 1 before work-item 1 wrote
// it (the previous group's value, or the initial -1).
TEST(WorkItemExecutor, BarrierMakesNeighboursWritesVisible) {
  constexpr uint64_t group = 8;
  NdRange range;
  range.global_size[0] = 32;
  range.local_size[0] = group;
  std::array<int64_t, group> local;
  local.fill(-1);
  std::vector<int64_t> out(32, -2);
  WorkItemOptions options;
  options.uses_barriers = true;
  run_work_items(range, options, [&] {
    const uint64_t lid = query(WorkItemQuery::local_id);
    const uint64_t gid = query(WorkItemQuery::global_id);
    local[lid] = static_cast<int64_t>(gid * gid);
    tf_rt_barrier(1);
    const uint64_t next_gid = gid - lid + (lid + 1) % group;
    out[gid] = local[(lid + 1) % group] - static_cast<int64_t>(next_gid * next_gid);
  });
  EXPECT_EQ(out, std::vector<int64_t>(32, 0));
}

// Two barriers: a rotation through two __local arrays, plus the order in which the phases ran.
TEST(WorkItemExecutor, TwoBarriers) {
  constexpr uint64_t group = 4;
  NdRange range;
  range.global_size[0] = 8;
  range.local_size[0] = group;
  std::array<uint64_t, group> a{}, b{};
  std::vector<uint64_t> out(8, 0);
  std::vector<std::pair<uint64_t, int>> trace;  // (global id, phase)
  WorkItemOptions options;
  options.uses_barriers = true;
  run_work_items(range, options, [&] {
    const uint64_t lid = query(WorkItemQuery::local_id);
    const uint64_t gid = query(WorkItemQuery::global_id);
    trace.emplace_back(gid, 0);
    a[lid] = gid + 1;
    tf_rt_barrier(1);
    trace.emplace_back(gid, 1);
    b[lid] = a[(lid + 1) % group] * 10;
    tf_rt_barrier(1);
    trace.emplace_back(gid, 2);
    out[gid] = b[(lid + 1) % group];
  });
  // Item lid reads b[lid+1] = a[lid+2] * 10 = (gid of lid+2, in its group, + 1) * 10.
  EXPECT_EQ(out, (std::vector<uint64_t>{30, 40, 10, 20, 70, 80, 50, 60}));
  std::vector<std::pair<uint64_t, int>> expected;
  for (uint64_t g = 0; g < 2; ++g)
    for (int phase = 0; phase < 3; ++phase)
      for (uint64_t l = 0; l < group; ++l) expected.emplace_back(g * group + l, phase);
  EXPECT_EQ(trace, expected);
}

// Work-items that call no barrier at all under the fiber executor.
TEST(WorkItemExecutor, FibersWithoutBarrierCalls) {
  NdRange range;
  range.global_size[0] = 12;
  range.local_size[0] = 4;
  std::vector<uint64_t> order;
  WorkItemOptions options;
  options.uses_barriers = true;
  run_work_items(range, options, [&] { order.push_back(query(WorkItemQuery::global_id)); });
  EXPECT_EQ(order, (std::vector<uint64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
}

std::string error_of(const NdRange& range, const WorkItemOptions& options,
                     const std::function<void()>& item) {
  try {
    run_work_items(range, options, item);
  } catch (const WorkItemError& e) {
    return e.what();
  }
  return "(no WorkItemError)";
}

TEST(WorkItemExecutor, ItemReturnsWhileOthersWaitAtBarrier) {
  NdRange range;
  range.dimensions = 2;
  range.global_size[0] = 16;
  range.global_size[1] = 2;
  range.local_size[0] = 8;
  range.local_size[1] = 1;
  WorkItemOptions options;
  options.uses_barriers = true;
  std::vector<uint64_t> after_second;
  // In work-group (1,1,0), work-item 3 skips the second barrier.
  const std::string message = error_of(range, options, [&] {
    tf_rt_barrier(1);
    const bool divergent = query(WorkItemQuery::group_id, 0) == 1 &&
                           query(WorkItemQuery::group_id, 1) == 1 &&
                           query(WorkItemQuery::local_id) == 3;
    if (divergent) return;
    tf_rt_barrier(1);
    after_second.push_back(query(WorkItemQuery::global_id));
  });
  EXPECT_EQ(message,
            "work-group (1,1,0): work-item 3 returned while 3 work-items wait at barrier 2");
  EXPECT_EQ(after_second.size(), 3u * 8u);  // the three groups before it only
  EXPECT_EQ(seen(), single);
}

TEST(WorkItemExecutor, ItemReachesBarrierAfterOthersReturned) {
  NdRange range;
  range.global_size[0] = 4;
  range.local_size[0] = 4;
  WorkItemOptions options;
  options.uses_barriers = true;
  EXPECT_EQ(error_of(range, options,
                     [] {
                       if (query(WorkItemQuery::local_id) == 1) tf_rt_barrier(1);
                     }),
            "work-group (0,0,0): work-item 1 reached barrier 1 after 1 work-item returned");
  EXPECT_EQ(error_of(range, options,
                     [] {
                       if (query(WorkItemQuery::local_id) != 1) tf_rt_barrier(1);
                     }),
            "work-group (0,0,0): work-item 1 returned while 1 work-item waits at barrier 1");
}

TEST(WorkItemExecutor, BarrierWithoutFibers) {
  NdRange range;
  range.global_size[0] = 4;
  range.local_size[0] = 2;
  EXPECT_EQ(error_of(range, {}, [] { tf_rt_barrier(1); }),
            "barrier() in a kernel run without fibers");
  // A group of one work-item has nothing to wait for, with or without fibers.
  range.local_size[0] = 1;
  for (bool fibers : {false, true}) {
    WorkItemOptions options;
    options.uses_barriers = fibers;
    int calls = 0;
    run_work_items(range, options, [&] {
      tf_rt_barrier(1);
      ++calls;
    });
    EXPECT_EQ(calls, 4);
  }
}

TEST(WorkItemExecutor, ExceptionAfterBarrierPropagates) {
  NdRange range;
  range.global_size[0] = 12;
  range.local_size[0] = 4;
  WorkItemOptions options;
  options.uses_barriers = true;
  options.fiber_stack_bytes = 64 * 1024;
  std::vector<uint64_t> finished;
  try {
    run_work_items(range, options, [&] {
      tf_rt_barrier(1);
      if (query(WorkItemQuery::global_id) == 6) throw std::out_of_range("item 2 of group 1");
      finished.push_back(query(WorkItemQuery::global_id));
    });
    ADD_FAILURE() << "no exception";
  } catch (const std::out_of_range& e) {
    EXPECT_STREQ(e.what(), "item 2 of group 1");
  }
  // Group 0 whole, then items 0 and 1 of group 1; 3 of group 1 and group 2 never ran past it.
  EXPECT_EQ(finished, (std::vector<uint64_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(seen(), single);

  // Usable afterwards, on this thread, with and without fibers.
  std::vector<uint64_t> out(12, 0);
  std::array<uint64_t, 4> local{};
  run_work_items(range, options, [&] {
    const uint64_t lid = query(WorkItemQuery::local_id);
    local[lid] = query(WorkItemQuery::global_id);
    tf_rt_barrier(1);
    out[query(WorkItemQuery::global_id)] = local[3 - lid];
  });
  EXPECT_EQ(out, (std::vector<uint64_t>{3, 2, 1, 0, 7, 6, 5, 4, 11, 10, 9, 8}));
  EXPECT_THROW(run_work_items(range, {}, [] { throw std::runtime_error("plain"); }),
               std::runtime_error);
  EXPECT_EQ(seen(), single);
}

// Not every exception is a std::exception: the channel runtime ends a deadlocked run with one
// that is not. It leaves the fiber all the same, while the other work-items wait at a barrier.
TEST(WorkItemExecutor, NonStdExceptionLeavesFiber) {
  struct Stop {
    uint64_t gid;
  };
  NdRange range;
  range.global_size[0] = 8;
  range.local_size[0] = 8;
  WorkItemOptions options;
  options.uses_barriers = true;
  try {
    run_work_items(range, options, [] {
      if (query(WorkItemQuery::local_id) == 5) throw Stop{query(WorkItemQuery::global_id)};
      tf_rt_barrier(1);
    });
    ADD_FAILURE() << "no exception";
  } catch (const Stop& stop) {
    EXPECT_EQ(stop.gid, 5u);
  }
  EXPECT_EQ(seen(), single);
}

TEST(WorkItemExecutor, InvalidRanges) {
  const auto check = [](const NdRange& range, const std::string& message) {
    int calls = 0;
    try {
      run_work_items(range, {}, [&] { ++calls; });
      ADD_FAILURE() << "no exception for: " << message;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
    EXPECT_EQ(calls, 0);
  };
  NdRange range;
  range.dimensions = 0;
  check(range, "NDRange: 0 dimensions, not 1..3");
  range.dimensions = 4;
  check(range, "NDRange: 4 dimensions, not 1..3");
  range.dimensions = 2;
  range.global_size[1] = 0;
  check(range, "NDRange: global size 0 in dimension 1");
  range.global_size[1] = 4;
  range.local_size[0] = 0;
  check(range, "NDRange: local size 0 in dimension 0");
  range.local_size[0] = 1;
  range.dimensions = 3;
  range.global_size[2] = 10;
  range.local_size[2] = 4;
  check(range, "NDRange: global size 10 in dimension 2 is not a multiple of local size 4");
  range.global_size[0] = range.global_size[1] = range.global_size[2] = uint64_t{1} << 22;
  range.local_size[2] = 1;
  check(range, "NDRange: more than 2^64 work-items");
  // Unused dimensions are not checked.
  NdRange one;
  one.global_size[1] = 0;
  one.local_size[2] = 0;
  int calls = 0;
  run_work_items(one, {}, [&] { ++calls; });
  EXPECT_EQ(calls, 1);
}

TEST(WorkItemExecutor, FiberStacksTooLarge) {
  NdRange range;
  range.global_size[0] = 4;
  range.local_size[0] = 4;
  WorkItemOptions options;
  options.uses_barriers = true;
  options.fiber_stack_bytes = size_t{1} << 46;  // 4 x 64 TiB: more than a 47-bit address space
  int calls = 0;
  EXPECT_THROW(run_work_items(range, options, [&] { ++calls; }), WorkItemError);
  options.fiber_stack_bytes = size_t{1} << 62;  // the size itself overflows
  EXPECT_THROW(run_work_items(range, options, [&] { ++calls; }), WorkItemError);
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(seen(), single);
}

TEST(WorkItemExecutor, TinyStackRequestIsRoundedUp) {
  NdRange range;
  range.global_size[0] = 4;
  range.local_size[0] = 4;
  WorkItemOptions options;
  options.uses_barriers = true;
  options.fiber_stack_bytes = 1;
  std::vector<uint64_t> order;
  run_work_items(range, options, [&] {
    tf_rt_barrier(1);
    order.push_back(query(WorkItemQuery::local_id));
  });
  EXPECT_EQ(order, (std::vector<uint64_t>{0, 1, 2, 3}));
}

TEST(WorkItemExecutor, NotReentrantOnOneThread) {
  NdRange range;
  range.global_size[0] = 2;
  range.local_size[0] = 2;
  int inner_calls = 0;
  EXPECT_THROW(
      run_work_items(range, {}, [&] { run_work_items(range, {}, [&] { ++inner_calls; }); }),
      std::logic_error);
  EXPECT_THROW(run_work_items(range, {}, [&] { run_single_work_item([&] { ++inner_calls; }); }),
               std::logic_error);
  EXPECT_EQ(inner_calls, 0);
  EXPECT_EQ(seen(), single);
}

// Two threads run different launches at once (one with fibers, one without). A std::barrier in
// every work-item keeps them in lock step, so each thread asks for its ids while the other's
// launch is in the middle of its own.
TEST(WorkItemExecutor, TwoThreadsConcurrently) {
  std::barrier lock_step(2);
  NdRange a;
  a.global_size[0] = 12;
  a.local_size[0] = 4;
  a.global_offset[0] = 50;
  NdRange b;
  b.dimensions = 2;
  b.global_size[0] = 6;
  b.global_size[1] = 2;
  b.local_size[0] = 3;
  b.local_size[1] = 2;
  std::vector<std::tuple<uint64_t, uint64_t, uint64_t>> seen_a, seen_b;
  std::array<uint64_t, 4> local_a{};
  std::vector<uint64_t> out_a(12, 0);
  std::thread thread_a([&] {
    WorkItemOptions options;
    options.uses_barriers = true;
    options.fiber_stack_bytes = 64 * 1024;
    run_work_items(a, options, [&] {
      lock_step.arrive_and_wait();
      const uint64_t lid = query(WorkItemQuery::local_id);
      const uint64_t gid = query(WorkItemQuery::global_id);
      seen_a.emplace_back(gid, lid, query(WorkItemQuery::work_dim));
      local_a[lid] = gid;
      tf_rt_barrier(1);
      out_a[gid - 50] = local_a[(lid + 1) % 4];
    });
  });
  std::thread thread_b([&] {
    run_work_items(b, {}, [&] {
      lock_step.arrive_and_wait();
      seen_b.emplace_back(query(WorkItemQuery::global_id, 0), query(WorkItemQuery::global_id, 1),
                          query(WorkItemQuery::work_dim));
    });
  });
  thread_a.join();
  thread_b.join();
  std::vector<std::tuple<uint64_t, uint64_t, uint64_t>> expected_a, expected_b;
  for (uint64_t i = 0; i < 12; ++i) expected_a.emplace_back(50 + i, i % 4, 1);
  for (uint64_t g0 = 0; g0 < 2; ++g0)
    for (uint64_t l1 = 0; l1 < 2; ++l1)
      for (uint64_t l0 = 0; l0 < 3; ++l0) expected_b.emplace_back(g0 * 3 + l0, l1, 2);
  EXPECT_EQ(seen_a, expected_a);
  EXPECT_EQ(seen_b, expected_b);
  EXPECT_EQ(out_a, (std::vector<uint64_t>{51, 52, 53, 50, 55, 56, 57, 54, 59, 60, 61, 58}));
}

// 1024 fibers on 64 KiB stacks, each using a few KiB of its stack across three barriers.
TEST(WorkItemExecutor, LargeGroupWithBarriers) {
  constexpr uint64_t group = 1024;
  NdRange range;
  range.global_size[0] = 2 * group;
  range.local_size[0] = group;
  WorkItemOptions options;
  options.uses_barriers = true;
  options.fiber_stack_bytes = 64 * 1024;
  std::vector<uint64_t> local(group, 0);
  std::vector<uint64_t> out(2 * group, 0);
  run_work_items(range, options, [&] {
    const uint64_t lid = query(WorkItemQuery::local_id);
    const uint64_t gid = query(WorkItemQuery::global_id);
    volatile uint64_t scratch[512];  // 4 KiB on the fiber's stack, live across the barriers
    for (uint64_t i = 0; i < 512; ++i) scratch[i] = gid * 512 + i;
    local[lid] = gid;
    tf_rt_barrier(1);
    const uint64_t mirrored = local[group - 1 - lid];
    tf_rt_barrier(1);
    local[lid] = mirrored;
    tf_rt_barrier(1);
    uint64_t check = 0;
    for (uint64_t i = 0; i < 512; ++i) check += scratch[i] - (gid * 512 + i);
    out[gid] = local[group - 1 - lid] + check;  // its own gid again, if all went well
  });
  for (uint64_t i = 0; i < 2 * group; ++i) ASSERT_EQ(out[i], i) << "work-item " << i;
}

}  // namespace
}  // namespace threefold::runtime
