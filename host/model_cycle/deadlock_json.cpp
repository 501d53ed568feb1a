#include "model_cycle/deadlock_json.hpp"

#include <nlohmann/json.hpp>

namespace threefold::model {

nlohmann::json deadlock_json(const DeadlockError& deadlock) {
  nlohmann::json blocked = nlohmann::json::array();
  for (const BlockedCall& b : deadlock.blocked())
    blocked.push_back({{"waiter", b.waiter},
                       {"operation", b.operation},
                       {"channel", b.channel},
                       {"fill", b.fill},
                       {"depth", b.depth},
                       {"location", b.location},
                       {"waits_for", b.waits_for},
                       {"waits_for_finished", b.waits_for_finished},
                       {"waits_for_unlaunched", b.waits_for_unlaunched}});
  return {{"text", deadlock.what()},
          {"at_cycle", deadlock.cycle()},
          {"blocked", blocked},
          {"cycle", deadlock.wait_for_loop()}};
}

}  // namespace threefold::model
