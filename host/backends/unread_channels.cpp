#include "backends/unread_channels.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace threefold {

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
