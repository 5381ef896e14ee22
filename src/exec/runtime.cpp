#include "cramq/exec/runtime.h"

#include <exception>
#include <string>

#include "join.h"

namespace cramq::exec {

Runtime::Runtime(log::Writer& writer) : writer_(writer) {}

Runtime::~Runtime() {
  // Drop pending wake-ups before the fibers they point to; their frames are owned by plans.
  while (!queue_.empty()) queue_.pop();
}

void Runtime::SleepAwaiter::await_suspend(std::coroutine_handle<> h) {
  runtime->schedule(runtime->now_ + duration, h, runtime->current_);
}

void Runtime::schedule(TimeNs t, std::coroutine_handle<> handle, std::shared_ptr<detail::Fiber> fiber) {
  queue_.push(Wakeup{t, seq_++, handle, std::move(fiber)});
}

void Runtime::set_sampler(TimeNs period, std::function<void(TimeNs)> sampler) {
  sample_period_ = period > 0 ? period : 1;
  next_sample_ = now_;
  sampler_ = std::move(sampler);
}

void Runtime::advance_to(TimeNs t) {
  if (sampler_) {
    while (next_sample_ <= t) {
      sampler_(next_sample_);
      next_sample_ += sample_period_;
    }
  }
  now_ = t;
}

Result<Outcome> Runtime::run(Plan root) {
  auto main = std::make_shared<detail::Fiber>();
  main->root = std::move(root);
  schedule(now_, main->root.handle(), main);
  try {
    while (!queue_.empty() && !main->root.done()) {
      Wakeup wakeup = queue_.top();
      queue_.pop();
      if (wakeup.fiber->cancelled) continue;  // its frame is gone: the branch was evaporated
      advance_to(wakeup.t);
      current_ = wakeup.fiber;
      wakeup.handle.resume();
      if (current_->root.done()) fiber_finished(current_);
    }
    if (!main->root.done())
      return Status::internal("plan runtime: the root plan waits for nothing (deadlock)");
    advance_to(now_);
    Outcome outcome = main->root.take_outcome();
    current_.reset();
    return outcome;
  } catch (const std::exception& e) {
    current_.reset();
    return Status::internal(std::string("plan runtime: exception escaped a plan: ") + e.what());
  }
}

void Runtime::fiber_finished(const std::shared_ptr<detail::Fiber>& fiber) {
  if (fiber->join != nullptr) fiber->join->branch_finished(fiber->branch);
}

void Runtime::occasion_begin(log::TermId occasion) {
  if (holding_.insert(occasion).second) writer_.occasion_begin(occasion, now_);
}

void Runtime::occasion_end(log::TermId occasion) {
  if (holding_.erase(occasion) != 0) writer_.occasion_end(occasion, now_);
}

void Runtime::fluent(std::string_view name, log::TermId value) {
  const log::SymbolId id = writer_.symbol(name);
  auto [it, inserted] = fluents_.try_emplace(id, value);
  if (!inserted && it->second == value) return;
  it->second = value;
  writer_.fluent(id, value, now_);
}

log::TermId Runtime::fluent_value(std::string_view name) const {
  // symbol() interns; reading a fluent that was never set is rare enough for the cold path.
  auto it = fluents_.find(const_cast<log::Writer&>(writer_).symbol(name));
  return it == fluents_.end() ? log::kNoTerm : it->second;
}

log::DesignatorId Runtime::designator_create(log::DesignatorType type,
                                             std::span<const log::TermId> properties) {
  const log::DesignatorId id = writer_.new_designator_id();
  writer_.designator_create(id, type, properties, now_);
  return id;
}

}  // namespace cramq::exec
