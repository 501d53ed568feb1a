// The C++ side of the golden build: the OpenCL types and the channels the kernels use, as plain
// C++. Channels are unbounded queues; kernels run to completion in dataflow order, so a read of
// an empty channel means the dataflow order is wrong, and it throws.
#ifndef THREEFOLD_GOLDEN_RUNTIME_HPP
#define THREEFOLD_GOLDEN_RUNTIME_HPP

#include <cstddef>
#include <cstring>
#include <deque>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace threefold::golden {

struct int4 {
  int x, y, z, w;
};

// What the host learns of a program-scope channel after a run.
class ChannelBase {
 public:
  virtual ~ChannelBase() = default;
  virtual const char* name() const = 0;
  virtual size_t size() const = 0;
  virtual size_t max_fill() const = 0;
};

// The library's program-scope channels, for the host's report (one library per process image).
inline std::vector<const ChannelBase*>& channel_registry() {
  static std::vector<const ChannelBase*> channels;
  return channels;
}

template <typename T>
class Channel final : public ChannelBase {
 public:
  // `program_scope`: a channel declared in the kernel file (reported), not a host pipe's queue.
  Channel(const char* name, int declared_depth, bool program_scope = false)
      : name_(name), declared_depth_(declared_depth) {
    if (program_scope) channel_registry().push_back(this);
  }
  T read() {
    if (queue_.empty())
      throw std::logic_error(std::string("golden: read of empty channel ") + name_ +
                             " (its writer has not run, or wrote too little)");
    T value = queue_.front();
    queue_.pop_front();
    return value;
  }
  void write(const T& value) {
    queue_.push_back(value);
    if (queue_.size() > max_fill_) max_fill_ = queue_.size();
  }
  int read_into(T* value) {
    *value = read();
    return 0;
  }
  int write_from(const T* value) {
    write(*value);
    return 0;
  }
  size_t size() const override { return queue_.size(); }
  size_t max_fill() const override { return max_fill_; }
  int declared_depth() const { return declared_depth_; }
  const char* name() const override { return name_; }

 private:
  const char* name_;
  int declared_depth_;
  std::deque<T> queue_;
  size_t max_fill_ = 0;
};

// A host pipe as the host hands it to a launch: the values it wrote before, and after the
// kernel has run to completion, the values the kernel wrote.
struct HostPipeBytes {
  std::vector<std::byte> bytes;
};

// A launch's parameter i from args[i] (a pointer to its value, tf_launch convention); a host
// pipe parameter (Channel<T>&) is filled from its HostPipeBytes and emptied back into it.
template <typename P>
struct LaunchArg {
  explicit LaunchArg(void* slot) { std::memcpy(&value, slot, sizeof value); }
  P get() { return value; }
  void after() {}
  P value;
};

template <typename T>
struct LaunchArg<Channel<T>&> {
  explicit LaunchArg(void* slot) : channel("host pipe", 0) {
    std::memcpy(&pipe, slot, sizeof pipe);
    for (size_t at = 0; at + sizeof(T) <= pipe->bytes.size(); at += sizeof(T)) {
      T value;
      std::memcpy(&value, pipe->bytes.data() + at, sizeof value);
      channel.write(value);
    }
    pipe->bytes.clear();
  }
  Channel<T>& get() { return channel; }
  void after() {
    while (channel.size() > 0) {
      const T value = channel.read();
      const auto* raw = reinterpret_cast<const std::byte*>(&value);
      pipe->bytes.insert(pipe->bytes.end(), raw, raw + sizeof value);
    }
  }
  HostPipeBytes* pipe = nullptr;
  Channel<T> channel;
};

template <typename... P>
void call_with_args(void (*kernel)(P...), void** args) {
  [&]<size_t... I>(std::index_sequence<I...>) {
    std::tuple<LaunchArg<P>...> slots{LaunchArg<P>(args[I])...};
    kernel(std::get<I>(slots).get()...);
    (std::get<I>(slots).after(), ...);
  }
  (std::index_sequence_for<P...>{});
}

}  // namespace threefold::golden

// The library's C entry points for the backend: `tf_launch_<kernel>(void** args)` per kernel and
// the channel report.
#define THREEFOLD_GOLDEN_LAUNCH(name)                        \
  extern "C" void tf_launch_##name(void** args) {            \
    ::threefold::golden::call_with_args(kernel::name, args); \
  }
#define THREEFOLD_GOLDEN_CHANNEL_REPORT()                                           \
  extern "C" int tf_golden_channel_count() {                                        \
    return int(::threefold::golden::channel_registry().size());                     \
  }                                                                                 \
  extern "C" const char* tf_golden_channel(int i, size_t* size, size_t* max_fill) { \
    const auto* c = ::threefold::golden::channel_registry()[size_t(i)];             \
    *size = c->size();                                                              \
    *max_fill = c->max_fill();                                                      \
    return c->name();                                                               \
  }

#endif
