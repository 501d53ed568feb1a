#include "backends/unread_channels.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

namespace threefold {

std::optional<int> declared_depth(const model::SdkProgram& program, const std::string& element) {
  for (const model::ChannelInfo& c : program.channels)
    for (uint64_t i = 0; i < c.elements(); ++i)
      if (c.element_name(i) == element) return c.depth;
  return std::nullopt;
}

UnreadChannel unread_channel(std::string channel, int depth, size_t values,
                             const std::vector<ChannelEnd>& ends) {
  std::set<std::string> readers, writers;
  for (const ChannelEnd& end : ends) {
    if (end.read)
      readers.insert(fmt::format("{} at {}{}", end.kernel, end.location,
                                 end.launched ? "" : ", never launched"));
    else if (end.launched)
      writers.insert(fmt::format("{} at {}", end.kernel, end.location));
  }
  return {std::move(channel), depth, values,
          writers.empty() ? std::string("the host") : fmt::format("{}", fmt::join(writers, "; ")),
          readers.empty() ? std::string("none") : fmt::format("{}", fmt::join(readers, "; "))};
}

std::vector<UnreadChannel> beyond_depth(std::vector<UnreadChannel> left) {
  std::erase_if(left,
                [](const UnreadChannel& c) { return c.values <= size_t(std::max(c.depth, 1)); });
  return left;
}

std::string board_deadlock_report(const std::vector<UnreadChannel>& beyond,
                                  const std::string& build) {
  std::string text = fmt::format(
      "deadlock on the board: a writer waits for ever once its channel holds its depth, and "
      "these channels ended fuller than that ({})",
      build);
  for (const UnreadChannel& c : beyond)
    text += fmt::format(
        "\n  channel {} (depth {}) ends with {} values unread, written by {}; its readers took no "
        "more: {}",
        c.channel, c.depth, c.values, c.writers, c.readers);
  return text;
}

}  // namespace threefold
