#pragma once
// A build whose channels hold more than their depth (golden and ir have no bound; PoCL's rings
// round up) cannot see the board's writer stop once a channel is full. A channel that ends
// holding more values than its depth had a writer the board would have stopped for ever, since
// its readers never took those values: on the board, a deadlock.
#include <string>
#include <vector>

namespace threefold {

struct UnreadChannel {
  std::string channel;
  int depth = 0;
  size_t values = 0;    // left unread at the end
  std::string writers;  // "kernel at file.cl:12"
  std::string readers;  // "kernel at file.cl:18, never launched", or "none"
};

// The channels that ended fuller than their depth, of those given.
std::vector<UnreadChannel> beyond_depth(std::vector<UnreadChannel> left);
// The DeadlockError message for them; `build` says why this build let them fill.
std::string board_deadlock_report(const std::vector<UnreadChannel>& beyond,
                                  const std::string& build);

}  // namespace threefold
