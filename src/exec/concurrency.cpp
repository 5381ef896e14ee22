// par and pursue: each branch runs on its own fiber; the join resumes the awaiting plan when decided.
#include <utility>

#include "cramq/exec/runtime.h"
#include "join.h"

namespace cramq::exec {

Runtime::JoinAwaiter::JoinAwaiter(Runtime* runtime, bool pursue, std::vector<Plan> branches)
    : join_(std::make_unique<detail::Join>()) {
  join_->runtime = runtime;
  join_->pursue = pursue;
  join_->pending = std::move(branches);
}

Runtime::JoinAwaiter::JoinAwaiter(JoinAwaiter&&) noexcept = default;

Runtime::JoinAwaiter::~JoinAwaiter() {
  if (join_) join_->evaporate_unfinished();
}

bool Runtime::JoinAwaiter::await_ready() const noexcept {
  return join_->pending.empty();
}

void Runtime::JoinAwaiter::await_suspend(std::coroutine_handle<> h) {
  detail::Join& join = *join_;
  Runtime& runtime = *join.runtime;
  join.parent = h;
  join.parent_fiber = runtime.current_;
  const std::size_t n = join.pending.size();
  join.result.outcomes.assign(n, Outcome{});
  join.result.evaporated.assign(n, false);
  join.finished.assign(n, false);
  join.remaining = n;
  const auto& parent_stack = join.parent_fiber->task_stack;
  for (std::size_t i = 0; i < n; ++i) {
    auto fiber = std::make_shared<detail::Fiber>();
    fiber->root = std::move(join.pending[i]);
    if (!parent_stack.empty()) fiber->task_stack.push_back(parent_stack.back());
    fiber->join = &join;
    fiber->branch = i;
    join.fibers.push_back(fiber);
    runtime.schedule(runtime.now_, fiber->root.handle(), fiber);
  }
  join.pending.clear();
}

JoinResult Runtime::JoinAwaiter::await_resume() {
  return std::move(join_->result);
}

namespace detail {

void Join::branch_finished(std::size_t index) {
  Fiber& fiber = *fibers[index];
  finished[index] = true;
  --remaining;
  result.outcomes[index] = fiber.root.take_outcome();
  fiber.root.reset();
  if (decided) return;
  const Outcome& outcome = result.outcomes[index];
  if (pursue || !outcome.ok || remaining == 0) {
    decided = true;
    result.decided_by = index;
    result.ok = pursue ? outcome.ok : outcome.ok && remaining == 0;
    evaporate_unfinished();
    runtime->schedule(runtime->now_, parent, parent_fiber);
  }
}

void Join::evaporate_unfinished() {
  for (std::size_t i = 0; i < fibers.size(); ++i) {
    if (finished[i] || fibers[i]->cancelled) continue;
    fibers[i]->cancelled = true;
    result.evaporated[i] = true;
    fibers[i]->root.reset();
  }
}

}  // namespace detail
}  // namespace cramq::exec
