// The state of one par/pursue while its branches run (internal to the runtime).
#pragma once

#include <coroutine>
#include <memory>
#include <vector>

#include "cramq/exec/runtime.h"

namespace cramq::exec::detail {

struct Join {
  Runtime* runtime = nullptr;
  bool pursue = false;
  std::vector<std::shared_ptr<Fiber>> fibers;
  std::vector<Plan> pending;  // the branches before they are started
  JoinResult result;
  std::vector<bool> finished;
  std::size_t remaining = 0;
  bool decided = false;
  std::coroutine_handle<> parent;
  std::shared_ptr<Fiber> parent_fiber;

  // Called by the scheduler when branch `index` has returned.
  void branch_finished(std::size_t index);
  // Destroys every branch that has not ended (their TaskScopes log Evaporated).
  void evaporate_unfinished();
};

}  // namespace cramq::exec::detail
