#include "golden/golden_kernels.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "golden/golden_library.hpp"

namespace threefold {
namespace {

class GoldenKernels final : public DesignKernels {
 public:
  GoldenKernels(Design design, const KernelConfig& config)
      : library_(load_golden_library(std::string(design_name(design)), config.defines())),
        deadline_us_(int(config.params.deadline_us)) {}

  void simple_aggregate(std::span<const int32_t> events, int scr, bool initialize, bool flush,
                        std::span<int32_t> out) override {
    static constexpr auto name = "tf_simple_aggregate";
    library_->function<void(const int*, int, int, int*, int, int, int)>(name)(
        events.data(), int(events.size() / EVENT_STRIDE), deadline_us_, out.data(), scr, initialize,
        flush);
  }

  void combined_aggregate(std::span<const int32_t> events, bool initialize, bool flush,
                          std::span<int32_t> out) override {
    library_->function<void(const int*, int, int, int*, int, int)>("tf_combined_aggregate")(
        events.data(), int(events.size() / PACKED_EVENT_STRIDE), deadline_us_, out.data(),
        initialize, flush);
  }

  void channels_run(std::span<const int32_t> events, bool initialize, bool flush,
                    std::span<int32_t> out) override {
    int max_fill = 0;
    const int left = library_->function<int(const int*, int, int, int*, int, int, int*)>(
        "tf_channels_run")(events.data(), int(events.size() / PACKED_EVENT_STRIDE), deadline_us_,
                           out.data(), initialize, flush, &max_fill);
    if (left != 0)
      throw std::runtime_error(fmt::format("golden channels: {} events left in ca2p", left));
    ca2p_max_fill_ = std::max(ca2p_max_fill_, max_fill);
  }

  void hostpipes_stream(std::span<const int32_t> events, std::span<int32_t> out) override {
    library_->function<int(const int*, int, int, int*)>("tf_hostpipes_run")(
        events.data(), int(events.size() / 4), deadline_us_, out.data());
  }

  std::string execution_mode() const override {
    return "golden C++, dataflow order, unbounded channels";
  }
  std::map<std::string, int> channel_max_fill() const override {
    if (ca2p_max_fill_ == 0) return {};
    return {{"ca2p", ca2p_max_fill_}};
  }

 private:
  std::shared_ptr<SharedObject> library_;
  int deadline_us_;
  int ca2p_max_fill_ = 0;
};

}  // namespace

std::unique_ptr<DesignKernels> make_golden_kernels(Design design, const KernelConfig& config) {
  return std::make_unique<GoldenKernels>(design, config);
}

}  // namespace threefold
