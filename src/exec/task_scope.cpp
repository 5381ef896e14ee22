#include <algorithm>
#include <vector>

#include "cramq/exec/runtime.h"

namespace cramq::exec {

TaskScope::TaskScope(Runtime& runtime, std::string_view routine, log::TermId goal)
    : runtime_(runtime), fiber_(runtime.current_.get()), id_(runtime.writer_.new_task_id()) {
  const log::TaskId parent = fiber_->task_stack.empty() ? log::kNoTask : fiber_->task_stack.back();
  log::Writer& writer = runtime_.writer_;
  writer.task_begin(id_, parent, writer.symbol(routine), goal, runtime_.now_);
  writer.task_status(id_, log::TaskStatus::kActive, runtime_.now_);
  fiber_->task_stack.push_back(id_);
  ++runtime_.tasks_started_;
}

TaskScope::~TaskScope() {
  if (!ended_) end(log::TaskStatus::kEvaporated, log::kNoTerm);
}

void TaskScope::end(log::TaskStatus outcome, log::TermId result) {
  ended_ = true;
  runtime_.writer_.task_end(id_, outcome, result, runtime_.now_);
  // Evaporation destroys frames outermost-first only across fibers; within one fiber the innermost
  // task is normally last, but search rather than assume.
  auto& stack = fiber_->task_stack;
  auto it = std::find(stack.rbegin(), stack.rend(), id_);
  if (it != stack.rend()) stack.erase(std::next(it).base());
}

Outcome TaskScope::done(log::TermId result) {
  end(log::TaskStatus::kDone, result);
  return Outcome::success(result);
}

Outcome TaskScope::fail(std::string_view failure_class, std::initializer_list<Attribute> attributes) {
  log::Writer& writer = runtime_.writer_;
  std::vector<log::FailureAttribute> attrs;
  attrs.reserve(attributes.size());
  for (const Attribute& a : attributes)
    attrs.push_back(log::FailureAttribute{writer.symbol(a.first), a.second});
  const log::FailureId failure = writer.new_failure_id();
  writer.failure(failure, id_, writer.symbol(failure_class), attrs, runtime_.now_);
  ++runtime_.failures_raised_;
  end(log::TaskStatus::kFailed, log::kNoTerm);
  return Outcome{false, failure, std::string(failure_class), log::kNoTerm};
}

Outcome TaskScope::propagate(const Outcome& failed) {
  end(log::TaskStatus::kFailed, log::kNoTerm);
  return failed;
}

}  // namespace cramq::exec
