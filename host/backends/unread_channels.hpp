#pragma once
// A build whose channels hold more than their depth (golden and ir have no bound; PoCL's rings
// round up) cannot see the board's writer stop once a channel is full. A channel that ends
// holding more values than its depth had a writer the board would have stopped for ever, since
// its readers never took those values: on the board, a deadlock.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "frontend/sdk_program.hpp"

namespace threefold {

// One channel call in the source, as a backend's site table gives it.
struct ChannelEnd {
  std::string kernel;    // as reports name it
  std::string location;  // "file.cl:12"
  bool read = false;
  bool launched = false;  // its kernel was launched in this run
};

struct UnreadChannel {
  std::string channel;
  int depth = 0;
  size_t values = 0;    // left unread at the end
  std::string writers;  // "kernel at file.cl:12", or "the host"
  std::string readers;  // "kernel at file.cl:18, never launched", or "none"
};

// The declared depth of a channel element ("ch", "ch[2]"); none for a host pipe.
std::optional<int> declared_depth(const model::SdkProgram& program, const std::string& element);

// A channel that ended holding `values`, with its launched writers and every reader.
UnreadChannel unread_channel(std::string channel, int depth, size_t values,
                             const std::vector<ChannelEnd>& ends);

// The channels that ended fuller than their depth, of those given.
std::vector<UnreadChannel> beyond_depth(std::vector<UnreadChannel> left);
// The DeadlockError message for them; `build` says why this build let them fill.
std::string board_deadlock_report(const std::vector<UnreadChannel>& beyond,
                                  const std::string& build);

}  // namespace threefold
