// The channel runtime of the golden and ir builds, driven the way native kernel code drives it:
// through tf_rt_channel, from kernel bodies on the runtime's threads. No test sleeps to order
// threads: each outcome is forced by the channel data itself.
#include "runtime/thread_runtime.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <numeric>
#include <thread>

namespace threefold::runtime {
namespace {

using namespace std::chrono_literals;

template <class T>
T read(void* channel, int site = -1) {
  T value{};
  EXPECT_EQ(tf_rt_channel(0, channel, &value, static_cast<int>(sizeof(T)), site), 1);
  return value;
}

template <class T>
void write(void* channel, const T& value, int site = -1) {
  T copy = value;
  EXPECT_EQ(tf_rt_channel(2, channel, &copy, static_cast<int>(sizeof(T)), site), 1);
}

template <class T>
int try_read(void* channel, T& value, int site = -1) {
  return tf_rt_channel(1, channel, &value, static_cast<int>(sizeof(T)), site);
}

template <class T>
int try_write(void* channel, const T& value, int site = -1) {
  T copy = value;
  return tf_rt_channel(3, channel, &copy, static_cast<int>(sizeof(T)), site);
}

// Channel identities: only the addresses matter, as for the globals of a kernel module.
struct Channels {
  int a = 0, b = 0, c = 0;
};

TEST(ThreadRuntime, ProducerConsumerTenThousandIntsArriveInOrder) {
  ThreadRuntime rt;
  Channels ch;
  rt.declare_channel(&ch.a, "numbers", sizeof(int));
  std::vector<int> received;
  rt.launch("producer", [&] {
    for (int i = 0; i < 10000; ++i) write(&ch.a, i * 3 + 1);
  });
  rt.launch("consumer", [&] {
    for (int i = 0; i < 10000; ++i) received.push_back(read<int>(&ch.a));
  });
  rt.wait();
  ASSERT_EQ(received.size(), 10000u);
  for (int i = 0; i < 10000; ++i)
    ASSERT_EQ(received[static_cast<size_t>(i)], i * 3 + 1) << "value " << i;
  EXPECT_TRUE(rt.leftover_warnings().empty());
}

TEST(ThreadRuntime, ChannelArrayElementsKeepTheirDataApart) {
  static int ch[4];  // a channel array: each element is its own channel
  ThreadRuntime rt;
  for (int i = 0; i < 4; ++i)
    rt.declare_channel(&ch[i], "ch[" + std::to_string(i) + "]", sizeof(int));
  for (int i = 0; i < 4; ++i)
    rt.launch("producer", [i] {
      for (int k = 0; k < 500; ++k) write(&ch[i], i * 1000 + k);
    });
  std::array<std::vector<int>, 4> received;
  rt.launch("consumer", [&] {
    // Elements in turn, the last first: each read must see only its own element's data.
    for (int k = 0; k < 500; ++k)
      for (int i = 3; i >= 0; --i) received[static_cast<size_t>(i)].push_back(read<int>(&ch[i]));
  });
  rt.wait();
  for (int i = 0; i < 4; ++i) {
    std::vector<int> expected(500);
    std::iota(expected.begin(), expected.end(), i * 1000);
    EXPECT_EQ(received[static_cast<size_t>(i)], expected) << "ch[" << i << "]";
  }
  const auto fills = rt.channel_max_fill();
  ASSERT_EQ(fills.size(), 4u);
  EXPECT_TRUE(fills.contains("ch[0]") && fills.contains("ch[3]"));
}

// Readers of one channel (compute units) each take a value once; none is lost or duplicated,
// and the hand-over of values to sleeping readers never looks like a deadlock.
TEST(ThreadRuntime, ManyReadersOfOneChannelShareItsValues) {
  ThreadRuntime rt;
  Channels ch;
  rt.declare_channel(&ch.a, "work", sizeof(int));
  std::array<std::vector<int>, 4> taken;
  for (size_t r = 0; r < 4; ++r)
    rt.launch("worker.cu" + std::to_string(r), [&, r] {
      for (int k = 0; k < 1000; ++k) taken[r].push_back(read<int>(&ch.a));
    });
  rt.launch("dispatcher", [&] {
    for (int i = 0; i < 4000; ++i) write(&ch.a, i);
  });
  rt.wait();
  std::vector<int> all;
  for (const auto& mine : taken) {
    EXPECT_TRUE(std::is_sorted(mine.begin(), mine.end()));  // FIFO order within each reader
    all.insert(all.end(), mine.begin(), mine.end());
  }
  std::sort(all.begin(), all.end());
  std::vector<int> expected(4000);
  std::iota(expected.begin(), expected.end(), 0);
  EXPECT_EQ(all, expected);
}

TEST(ThreadRuntime, NonBlockingReadOfAnEmptyChannelReturnsZeroAndZeroFills) {
  ThreadRuntime rt;
  Channels ch;
  rt.declare_channel(&ch.a, "empty", sizeof(std::uint64_t));
  int status = -1;
  std::uint64_t value = 0xabababababababab;
  rt.launch("poller", [&] { status = try_read(&ch.a, value); });
  rt.wait();
  EXPECT_EQ(status, 0);
  EXPECT_EQ(value, 0u);
}

TEST(ThreadRuntime, NonBlockingWriteAlwaysHappensAndNonBlockingReadTakesIt) {
  ThreadRuntime rt;
  Channels ch;
  rt.declare_channel(&ch.a, "x", sizeof(int));
  std::vector<int> statuses;
  int first = 0, second = 0;
  rt.launch("kernel", [&] {
    statuses.push_back(try_write(&ch.a, 41));
    statuses.push_back(try_write(&ch.a, 42));
    statuses.push_back(try_read(&ch.a, first));
    statuses.push_back(try_read(&ch.a, second));
  });
  rt.wait();
  EXPECT_EQ(statuses, (std::vector<int>{1, 1, 1, 1}));
  EXPECT_EQ(first, 41);
  EXPECT_EQ(second, 42);
}

TEST(ThreadRuntime, AutorunStageDoublesValuesAndTheRunEndsNormally) {
  ThreadRuntime rt;
  Channels ch;
  rt.declare_channel(&ch.a, "in", sizeof(int));
  rt.declare_channel(&ch.b, "out", sizeof(int));
  std::atomic<int> invocations = 0;
  // One value per invocation: the runtime must call the body again each time it returns.
  rt.launch_autorun("doubler", [&] {
    ++invocations;
    write(&ch.b, 2 * read<int>(&ch.a));
  });
  rt.launch("producer", [&] {
    for (int i = 1; i <= 100; ++i) write(&ch.a, i);
  });
  std::vector<int> received;
  rt.launch("consumer", [&] {
    for (int i = 0; i < 100; ++i) received.push_back(read<int>(&ch.b));
  });
  rt.wait();
  std::vector<int> expected;
  for (int i = 1; i <= 100; ++i) expected.push_back(2 * i);
  EXPECT_EQ(received, expected);
  EXPECT_EQ(invocations.load(), 101);  // the 101st is the one that was waiting when the run ended
  EXPECT_TRUE(rt.leftover_warnings().empty());
}

TEST(ThreadRuntime, WrongOrderPairDeadlocks) {
  ThreadRuntime rt;
  Channels ch;
  rt.declare_channel(&ch.a, "first", sizeof(int));
  rt.declare_channel(&ch.b, "second", sizeof(int));
  rt.set_sites({{"wrong_order.cl:14", "read", "second", "reader"},
                {"wrong_order.cl:15", "write", "first", "reader"},
                {"wrong_order.cl:22", "read", "first", "writer"},
                {"wrong_order.cl:23", "write", "second", "writer"}});
  rt.launch("reader", [&] { write(&ch.a, read<int>(&ch.b, 0), 1); });
  rt.launch("writer", [&] { write(&ch.b, read<int>(&ch.a, 2), 3); });
  try {
    rt.wait();
    FAIL() << "no deadlock reported";
  } catch (const DeadlockError& e) {
    EXPECT_EQ(std::string(e.what()),
              "deadlock: every live kernel is blocked\n"
              "  reader blocked on read of channel second (0 values) at wrong_order.cl:14\n"
              "  writer blocked on read of channel first (0 values) at wrong_order.cl:22");
  }
}

TEST(ThreadRuntime, ReaderOfAWriterThatFinishedWithoutWritingDeadlocks) {
  ThreadRuntime rt;
  Channels ch;
  rt.declare_channel(&ch.a, "data", sizeof(int));
  rt.set_sites({{"finished_writer.cl:9", "read", "data", "reader"},
                {"finished_writer.cl:3", "write", "data", "writer"}});
  const bool enabled = false;
  rt.launch("writer", [&] {
    if (enabled) write(&ch.a, 1, 1);
  });
  rt.launch("reader", [&] { read<int>(&ch.a, 0); });
  try {
    rt.wait();
    FAIL() << "no deadlock reported";
  } catch (const DeadlockError& e) {
    EXPECT_EQ(std::string(e.what()),
              "deadlock: every live kernel is blocked\n"
              "  reader blocked on read of channel data (0 values) at finished_writer.cl:9: "
              "waiting for a writer that has finished (writer)");
  }
}

// Without kernels in the site table the runtime cannot name the writer, only the suspects.
TEST(ThreadRuntime, ReaderOfAFinishedWriterDeadlocksWithoutKernelsInTheSiteTable) {
  ThreadRuntime rt;
  Channels ch;
  rt.declare_channel(&ch.a, "data", sizeof(int));
  rt.set_sites({{"finished_writer.cl:9", "read", "data", ""}});
  rt.launch("writer", [] {});
  rt.launch("reader", [&] { read<int>(&ch.a, 0); });
  try {
    rt.wait();
    FAIL() << "no deadlock reported";
  } catch (const DeadlockError& e) {
    EXPECT_EQ(std::string(e.what()),
              "deadlock: every live kernel is blocked\n"
              "  reader blocked on read of channel data (0 values) at finished_writer.cl:9: "
              "waiting for a writer that has finished or never ran (finished: writer)");
  }
}

// A writer seen writing (two values of the three read) is named even without a site table.
TEST(ThreadRuntime, ReaderOfAWriterThatStoppedEarlyDeadlocks) {
  ThreadRuntime rt;
  Channels ch;
  rt.declare_channel(&ch.a, "data", sizeof(int));
  rt.launch("writer", [&] {
    write(&ch.a, 1);
    write(&ch.a, 2);
  });
  int got = 0;
  rt.launch("reader", [&] {
    got += read<int>(&ch.a);
    got += read<int>(&ch.a);
    got += read<int>(&ch.a, 7);
  });
  try {
    rt.wait();
    FAIL() << "no deadlock reported";
  } catch (const DeadlockError& e) {
    EXPECT_EQ(std::string(e.what()),
              "deadlock: every live kernel is blocked\n"
              "  reader blocked on read of channel data (0 values) at unknown site 7: "
              "waiting for a writer that has finished (writer)");
  }
  EXPECT_EQ(got, 3);
}

// An autorun kernel waiting for input is part of a deadlock's picture.
TEST(ThreadRuntime, DeadlockReportIncludesBlockedAutorunKernels) {
  ThreadRuntime rt;
  Channels ch;
  rt.declare_channel(&ch.a, "in", sizeof(int));
  rt.declare_channel(&ch.b, "out", sizeof(int));
  rt.set_sites({{"pipe.cl:5", "read", "in", "stage"},
                {"pipe.cl:6", "write", "out", "stage"},
                {"pipe.cl:12", "write", "in", "producer"},
                {"pipe.cl:20", "read", "out", "consumer"}});
  rt.launch("consumer", [&] {
    read<int>(&ch.b, 3);
    read<int>(&ch.b, 3);
  });
  rt.launch_autorun("stage", [&] { write(&ch.b, read<int>(&ch.a, 0), 1); });
  rt.launch("producer", [&] { write(&ch.a, 1, 2); });  // one value where two are needed
  try {
    rt.wait();
    FAIL() << "no deadlock reported";
  } catch (const DeadlockError& e) {
    EXPECT_EQ(std::string(e.what()),
              "deadlock: every live kernel is blocked\n"
              "  consumer blocked on read of channel out (0 values) at pipe.cl:20\n"
              "  stage (autorun) blocked on read of channel in (0 values) at pipe.cl:5: "
              "waiting for a writer that has finished (producer)");
  }
}

TEST(ThreadRuntime, LeftoverDataIsReportedAfterANormalEnd) {
  ThreadRuntime rt;
  Channels ch;
  rt.declare_channel(&ch.a, "x", sizeof(int));
  rt.declare_channel(&ch.b, "y", sizeof(int));
  rt.declare_channel(&ch.c, "z", sizeof(int));
  rt.launch("writer", [&] {
    for (int i = 0; i < 3; ++i) write(&ch.a, i);
    write(&ch.c, 9);
    write(&ch.b, 5);
  });
  rt.launch("reader", [&] { EXPECT_EQ(read<int>(&ch.b), 5); });
  rt.wait();
  EXPECT_EQ(rt.leftover_warnings(),
            (std::vector<std::string>{"channel x: 3 values left", "channel z: 1 value left"}));
}

TEST(ThreadRuntime, MaxFillIsTheLargestBacklogOfEachChannel) {
  ThreadRuntime rt;
  Channels ch;
  int ack = 0;
  rt.declare_channel(&ch.a, "data", sizeof(int));
  rt.declare_channel(&ch.b, "go", sizeof(int));
  rt.declare_channel(&ack, "ack", sizeof(int));
  rt.declare_channel(&ch.c, "unused", sizeof(int));
  // A handshake fixes the backlog: five values wait before the consumer starts, and the last
  // three are written only after it has drained them.
  rt.launch("producer", [&] {
    for (int i = 0; i < 5; ++i) write(&ch.a, i);
    write(&ch.b, 1);
    read<int>(&ack);
    for (int i = 5; i < 8; ++i) write(&ch.a, i);
  });
  rt.launch("consumer", [&] {
    read<int>(&ch.b);
    for (int i = 0; i < 5; ++i) EXPECT_EQ(read<int>(&ch.a), i);
    write(&ack, 1);
    for (int i = 5; i < 8; ++i) EXPECT_EQ(read<int>(&ch.a), i);
  });
  rt.wait();
  EXPECT_EQ(rt.channel_max_fill(),
            (std::map<std::string, int>{{"ack", 1}, {"data", 5}, {"go", 1}, {"unused", 0}}));
}

template <size_t N>
struct Payload {
  std::array<unsigned char, N> bytes;
  bool operator==(const Payload&) const = default;
};

template <size_t N>
Payload<N> pattern(int seed) {
  Payload<N> p{};
  for (size_t i = 0; i < N; ++i)
    p.bytes[i] = static_cast<unsigned char>(seed * 31 + static_cast<int>(i) * 7 + 1);
  return p;
}

TEST(ThreadRuntime, SixteenAndSixtyFourBytePayloadsRoundTrip) {
  ThreadRuntime rt;
  Channels ch;
  rt.declare_channel(&ch.a, "int4s", 16);
  rt.declare_channel(&ch.b, "lines", 64);
  rt.launch("producer", [&] {
    for (int i = 0; i < 200; ++i) {
      write(&ch.a, pattern<16>(i));
      write(&ch.b, pattern<64>(i));
    }
  });
  int mismatches = 0;
  rt.launch("consumer", [&] {
    for (int i = 0; i < 200; ++i) {
      if (!(read<Payload<64>>(&ch.b) == pattern<64>(i))) ++mismatches;
      if (!(read<Payload<16>>(&ch.a) == pattern<16>(i))) ++mismatches;
    }
  });
  rt.wait();
  EXPECT_EQ(mismatches, 0);
}

TEST(ThreadRuntime, TimeoutNamesTheKernelsStillRunning) {
  std::atomic<bool> release = false;
  {
    ThreadRuntime rt;
    Channels ch;
    rt.declare_channel(&ch.a, "never", sizeof(int));
    rt.set_sites({{"slow.cl:4", "read", "never", "waiter"}});
    // Spins without channel calls: only the flag below can end it.
    rt.launch("spinner", [&] {
      while (!release.load()) std::this_thread::yield();
    });
    rt.launch("waiter", [&] { read<int>(&ch.a, 0); });
    // Polls forever: ended by its next channel call once the run is stopped.
    rt.launch("poller", [&] {
      int v = 0;
      for (;;) try_read(&ch.a, v);
    });
    try {
      rt.wait(50ms);
      FAIL() << "no timeout reported";
    } catch (const TimeoutError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind("timeout: kernels still running after 50 ms\n", 0), 0u) << message;
      EXPECT_NE(message.find("\n  spinner (running)"), std::string::npos) << message;
      EXPECT_NE(message.find("\n  poller (running)"), std::string::npos) << message;
      EXPECT_NE(message.find("\n  waiter "), std::string::npos) << message;
    }
    release = true;  // the destructor joins every thread
  }
  EXPECT_EQ(ThreadRuntime::active(), nullptr);
}

TEST(ThreadRuntime, AKernelsExceptionIsRethrownAndTheOthersAreEnded) {
  ThreadRuntime rt;
  Channels ch;
  rt.declare_channel(&ch.a, "x", sizeof(int));
  rt.launch("waiter", [&] { read<int>(&ch.a); });
  rt.launch("thrower", [] { throw std::runtime_error("kernel failed"); });
  EXPECT_THROW(
      {
        try {
          rt.wait();
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "kernel failed");
          throw;
        }
      },
      std::runtime_error);
}

TEST(ThreadRuntime, MisusedChannelCallsEndTheRunWithTheirError) {
  {
    ThreadRuntime rt;
    Channels ch;
    rt.set_sites({{"bad.cl:2", "read", "x", "k"}});
    rt.launch("k", [&] { read<int>(&ch.a, 0); });
    try {
      rt.wait();
      FAIL() << "undeclared channel accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("undeclared channel"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.cl:2"), std::string::npos) << e.what();
    }
  }
  {
    ThreadRuntime rt;
    Channels ch;
    rt.declare_channel(&ch.a, "x", 4);
    rt.launch("k", [&] { write(&ch.a, std::int64_t{1}); });
    EXPECT_THROW(rt.wait(), std::invalid_argument);
  }
}

TEST(ThreadRuntime, DeclarationsAreChecked) {
  ThreadRuntime rt;
  Channels ch;
  EXPECT_THROW(rt.declare_channel(&ch.a, "x", 0), std::invalid_argument);
  EXPECT_THROW(rt.declare_channel(&ch.a, "x", 65), std::invalid_argument);
  rt.declare_channel(&ch.a, "x", 4);
  EXPECT_NO_THROW(rt.declare_channel(&ch.a, "x", 4));
  EXPECT_THROW(rt.declare_channel(&ch.a, "y", 4), std::invalid_argument);
}

TEST(ThreadRuntime, OneRuntimeIsActiveAtATime) {
  Channels ch;
  int v = 0;
  EXPECT_THROW(tf_rt_channel(1, &ch.a, &v, 4, -1), std::logic_error);
  {
    ThreadRuntime rt;
    EXPECT_EQ(ThreadRuntime::active(), &rt);
    EXPECT_THROW(ThreadRuntime second, std::logic_error);
    EXPECT_EQ(ThreadRuntime::active(), &rt);
  }
  EXPECT_EQ(ThreadRuntime::active(), nullptr);
}

TEST(ThreadRuntime, TheHostFillsBeforeLaunchAndDrainsAfterWait) {
  ThreadRuntime rt;
  Channels ch;
  rt.declare_channel(&ch.a, "in", sizeof(int));
  rt.declare_channel(&ch.b, "out", sizeof(int));
  for (int i = 0; i < 3; ++i) write(&ch.a, i + 10);
  int blocked_read = 0;
  EXPECT_THROW(tf_rt_channel(0, &ch.b, &blocked_read, 4, -1),
               std::logic_error);  // nobody to wait for
  rt.launch("copy", [&] {
    for (int i = 0; i < 3; ++i) write(&ch.b, read<int>(&ch.a));
  });
  rt.wait();
  for (int i = 0; i < 3; ++i) EXPECT_EQ(read<int>(&ch.b), i + 10);
  int v = 5;
  EXPECT_EQ(try_read(&ch.b, v), 0);
  EXPECT_EQ(v, 0);
}

TEST(ThreadRuntime, AnEmptyRunEndsAtOnce) {
  ThreadRuntime rt;
  rt.wait();
  EXPECT_TRUE(rt.leftover_warnings().empty());
  EXPECT_THROW(rt.wait(), std::logic_error);
  EXPECT_THROW(rt.launch("late", [] {}), std::logic_error);
}

TEST(ThreadRuntime, EachThreadKnowsItsKernel) {
  ThreadRuntime rt;
  std::string seen_a, seen_b;
  rt.launch("alpha", [&] { seen_a = ThreadRuntime::current_kernel(); });
  rt.launch("beta", [&] { seen_b = ThreadRuntime::current_kernel(); });
  rt.wait();
  EXPECT_EQ(seen_a, "alpha");
  EXPECT_EQ(seen_b, "beta");
  EXPECT_EQ(ThreadRuntime::current_kernel(), "");
}

// The host as a party of the run (the OpenCL platform's live host pipes), wait() on another
// thread as the platform runs it.
TEST(ThreadRuntime, AnAttachedHostStreamsThroughAKernelWhileItRuns) {
  ThreadRuntime rt;
  Channels ch;
  rt.declare_channel(&ch.a, "host_in", sizeof(int));
  rt.declare_channel(&ch.b, "host_out", sizeof(int));
  rt.attach_host();
  rt.launch("doubler", [&] {
    for (int i = 0; i < 100; ++i) write(&ch.b, 2 * read<int>(&ch.a));
  });
  std::thread waiter([&] { rt.wait(); });
  std::vector<int> got;
  for (int i = 0; i < 100; ++i) {
    int v = i;
    ASSERT_EQ(rt.channel(2, &ch.a, &v, sizeof v, -1), 1);
    // The kernel has all it needs for one value: host_read waits for it rather than failing.
    ASSERT_EQ(rt.host_read(&ch.b, &v, sizeof v, 10s), 1);
    got.push_back(v);
  }
  // Now the kernel has ended and nothing more will come: the read fails at once.
  int v = -1;
  EXPECT_EQ(rt.host_read(&ch.b, &v, sizeof v, 10s), 0);
  rt.detach_host();
  waiter.join();
  for (int i = 0; i < 100; ++i) EXPECT_EQ(got[size_t(i)], 2 * i);
}

TEST(ThreadRuntime, AHostReadFailsOnlyWhenTheKernelsWaitForTheHost) {
  ThreadRuntime rt;
  Channels ch;
  rt.declare_channel(&ch.a, "host_in", sizeof(int));
  rt.declare_channel(&ch.b, "host_out", sizeof(int));
  rt.attach_host();
  rt.launch("echo", [&] {
    for (;;) write(&ch.b, read<int>(&ch.a));
  });
  std::thread waiter([&] { EXPECT_THROW(rt.wait(), DeadlockError); });
  int v = 0;
  EXPECT_EQ(rt.host_read(&ch.b, &v, sizeof v, 10s), 0);  // echo waits for host_in
  // Attached, the host still may write: the run is not over, whatever the kernels wait for.
  v = 7;
  ASSERT_EQ(rt.channel(2, &ch.a, &v, sizeof v, -1), 1);
  ASSERT_EQ(rt.host_read(&ch.b, &v, sizeof v, 10s), 1);
  EXPECT_EQ(v, 7);
  rt.give_up("read of host pipe host_out");  // the wait ends with the report
  waiter.join();
}

}  // namespace
}  // namespace threefold::runtime
