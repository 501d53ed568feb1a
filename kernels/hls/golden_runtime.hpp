// The C++ side of the golden build: the OpenCL types and the channels the kernels use, as plain
// C++. Channels are unbounded queues; kernels run to completion in dataflow order, so a read of
// an empty channel means the dataflow order is wrong, and it throws.
#ifndef THREEFOLD_GOLDEN_RUNTIME_HPP
#define THREEFOLD_GOLDEN_RUNTIME_HPP

#include <cstddef>
#include <deque>
#include <stdexcept>
#include <string>

namespace threefold::golden {

struct int4 {
  int x, y, z, w;
};

template <typename T>
class Channel {
 public:
  Channel(const char* name, int declared_depth) : name_(name), declared_depth_(declared_depth) {}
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
  size_t size() const { return queue_.size(); }
  size_t max_fill() const { return max_fill_; }
  int declared_depth() const { return declared_depth_; }
  const char* name() const { return name_; }

 private:
  const char* name_;
  int declared_depth_;
  std::deque<T> queue_;
  size_t max_fill_ = 0;
};

}  // namespace threefold::golden

#endif
