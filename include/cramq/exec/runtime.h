// Runtime: the plan interpreter of the executor — a simulated clock, a deterministic scheduler for
// plans (fibers), the task tree, failures, par/pursue, fluents, designators and the belief state's
// occasions, all logged through a cramq::log::Writer as they happen.
//
// Time is simulated: it advances only when every runnable plan waits (`sleep`, a join); nothing reads
// the real clock, so the same plans with the same random draws give the same log. Wake-ups at equal
// times run in the order they were scheduled.
//
// Fibers: `run(root)` runs the root plan on the main fiber; `par` and `pursue` start each branch on a
// fiber of its own whose task parent is the task that was current when the join started. A fiber keeps
// a stack of its open tasks, so TaskScope knows its parent without being told.
//
// Thread-safety: none; one thread drives a Runtime. The Writer must outlive it. The Runtime never
// prints and never throws out of run(); an exception escaping a plan (a bug) becomes Status::internal.
#pragma once

#include <coroutine>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <memory>
#include <queue>
#include <span>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/core/term.h"
#include "cramq/core/time.h"
#include "cramq/exec/plan.h"
#include "cramq/log/writer.h"

namespace cramq::exec {

class Runtime;

namespace detail {
struct Join;
struct Fiber {
  Plan root;
  std::vector<log::TaskId> task_stack;  // open tasks, innermost last
  bool cancelled = false;
  Join* join = nullptr;  // the par/pursue this fiber is a branch of; null for the main fiber
  std::size_t branch = 0;
};
}  // namespace detail

// The result of a par or pursue. `decided_by` is the branch whose end ended the join: for pursue the
// first branch to end; for par the first branch to fail, or the last to finish when all succeed.
// Branches that had not ended by then were evaporated; their outcomes are default (ok, no result).
struct JoinResult {
  bool ok = true;  // pursue: the deciding branch's outcome; par: every branch succeeded
  std::size_t decided_by = 0;
  std::vector<Outcome> outcomes;
  std::vector<bool> evaporated;
};

// A task: the RAII frame of one node of the task tree. Construction logs task_begin (status Created)
// and the status Active, with the current fiber's innermost open task as parent. End it exactly once
// with done(), fail() or propagate(), whose Outcome the plan co_returns. A TaskScope destroyed without
// being ended — the plan was evaporated — logs the end Evaporated at the current time.
class TaskScope {
 public:
  using Attribute = std::pair<std::string_view, log::TermId>;

  TaskScope(Runtime& runtime, std::string_view routine, log::TermId goal = log::kNoTerm);
  ~TaskScope();
  TaskScope(const TaskScope&) = delete;
  TaskScope& operator=(const TaskScope&) = delete;

  log::TaskId id() const { return id_; }
  bool ended() const { return ended_; }

  Outcome done(log::TermId result = log::kNoTerm);
  // Raises a failure of `failure_class` under this task (logged once, with its attributes) and ends it
  // Failed.
  Outcome fail(std::string_view failure_class, std::initializer_list<Attribute> attributes = {});
  // Ends this task Failed because a subtask failed with `failed` and this task does not handle it.
  Outcome propagate(const Outcome& failed);

 private:
  void end(log::TaskStatus outcome, log::TermId result);

  Runtime& runtime_;
  detail::Fiber* fiber_;
  log::TaskId id_;
  bool ended_ = false;
};

class Runtime {
 public:
  explicit Runtime(log::Writer& writer);
  ~Runtime();
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  log::Writer& writer() { return writer_; }
  TimeNs now() const { return now_; }

  // Runs `root` on the main fiber until it finishes; returns its outcome. Plans still waiting then
  // (there are none unless a plan leaked a fiber) are dropped.
  Result<Outcome> run(Plan root);

  // Calls `sampler(t)` for t = 0, period, 2*period, ... up to the end of the run, each time before
  // the plans waiting for t run (the pose stream). period > 0.
  void set_sampler(TimeNs period, std::function<void(TimeNs)> sampler);

  // --- waiting and concurrency (co_await these inside a plan) ---
  struct SleepAwaiter {
    Runtime* runtime;
    TimeNs duration;
    bool await_ready() const noexcept { return false; }
    void await_suspend(std::coroutine_handle<> h);
    void await_resume() const noexcept {}
  };
  SleepAwaiter sleep(TimeNs duration) { return SleepAwaiter{this, duration < 0 ? 0 : duration}; }

  class JoinAwaiter {
   public:
    JoinAwaiter(Runtime* runtime, bool pursue, std::vector<Plan> branches);
    ~JoinAwaiter();  // evaporates branches still running (the awaiting plan itself was evaporated)
    JoinAwaiter(JoinAwaiter&&) noexcept;
    JoinAwaiter(const JoinAwaiter&) = delete;
    JoinAwaiter& operator=(const JoinAwaiter&) = delete;
    JoinAwaiter& operator=(JoinAwaiter&&) = delete;
    bool await_ready() const noexcept;
    void await_suspend(std::coroutine_handle<> h);
    JoinResult await_resume();

   private:
    std::unique_ptr<detail::Join> join_;
  };
  // Runs the branches concurrently; ends when all have succeeded or one has failed (the others are
  // then evaporated).
  JoinAwaiter par(std::vector<Plan> branches) { return JoinAwaiter(this, false, std::move(branches)); }
  // Runs the branches concurrently; ends when the first one ends, whatever its outcome, and
  // evaporates the others.
  JoinAwaiter pursue(std::vector<Plan> branches) { return JoinAwaiter(this, true, std::move(branches)); }

  // --- interning (cached by the Writer) ---
  log::SymbolId symbol(std::string_view text) { return writer_.symbol(text); }
  log::TermId atom(std::string_view name) { return writer_.atom(name); }
  log::TermId compound(std::string_view functor, std::initializer_list<log::TermId> args) {
    return writer_.compound(functor, std::span<const log::TermId>(args.begin(), args.size()));
  }
  log::TermId term(const Term& term) { return writer_.term(term); }

  // --- belief state and world events, logged at now() ---
  // Occasions are tracked: begin of one that holds and end of one that does not are ignored.
  void occasion_begin(log::TermId occasion);
  void occasion_end(log::TermId occasion);
  bool holds(log::TermId occasion) const { return holding_.count(occasion) != 0; }
  void event(log::TermId event) { writer_.event(event, now_); }
  // Logged only when the value changes.
  void fluent(std::string_view name, log::TermId value);
  log::TermId fluent_value(std::string_view name) const;
  void pose(log::SymbolId frame, const Pose& pose, TimeNs t) {
    writer_.pose(frame, t, pose.position, pose.orientation);
  }

  log::DesignatorId designator_create(log::DesignatorType type, std::span<const log::TermId> properties);
  log::DesignatorId designator_create(log::DesignatorType type,
                                      std::initializer_list<log::TermId> properties) {
    return designator_create(type, std::span<const log::TermId>(properties.begin(), properties.size()));
  }
  void designator_equate(log::DesignatorId designator, log::DesignatorId previous) {
    writer_.designator_equate(designator, previous, now_);
  }
  void designator_resolve(log::DesignatorId designator, log::TermId value) {
    writer_.designator_resolve(designator, value, now_);
  }

  std::uint64_t tasks_started() const { return tasks_started_; }
  std::uint64_t failures_raised() const { return failures_raised_; }

 private:
  friend class TaskScope;
  friend struct detail::Join;

  struct Wakeup {
    TimeNs t;
    std::uint64_t seq;
    std::coroutine_handle<> handle;
    std::shared_ptr<detail::Fiber> fiber;
  };
  struct Later {
    bool operator()(const Wakeup& a, const Wakeup& b) const { return a.t != b.t ? a.t > b.t : a.seq > b.seq; }
  };

  void schedule(TimeNs t, std::coroutine_handle<> handle, std::shared_ptr<detail::Fiber> fiber);
  void advance_to(TimeNs t);
  void fiber_finished(const std::shared_ptr<detail::Fiber>& fiber);

  log::Writer& writer_;
  TimeNs now_ = 0;
  std::uint64_t seq_ = 0;
  std::priority_queue<Wakeup, std::vector<Wakeup>, Later> queue_;
  std::shared_ptr<detail::Fiber> current_;
  TimeNs sample_period_ = 0;
  TimeNs next_sample_ = 0;
  std::function<void(TimeNs)> sampler_;
  std::unordered_set<log::TermId> holding_;
  std::unordered_map<log::SymbolId, log::TermId> fluents_;
  std::uint64_t tasks_started_ = 0;
  std::uint64_t failures_raised_ = 0;
};

}  // namespace cramq::exec
