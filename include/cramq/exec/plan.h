// Plan: the coroutine type every plan (routine, goal, construct) of the executor is written as.
//
// A Plan is a lazily started C++20 coroutine returning an Outcome. `co_await child` runs the child to
// completion on the same fiber (see runtime.h) and yields its Outcome; simulated time passes only at
// `co_await runtime.sleep(dt)` and at joins (`par`, `pursue`). A Plan owns its coroutine frame:
// destroying a Plan that has not finished destroys the frame and, recursively, the frames of the
// children it is waiting on; this is how a pursue evaporates its losing branches (TaskScope's
// destructor ends the task Evaporated). Not thread-safe: one Runtime drives all its plans on one thread.
//
// Coroutine parameters are copied into the frame, but references stay references: pass only objects
// that outlive the plan (the PlanContext) by reference, everything else by value.
#pragma once

#include <coroutine>
#include <exception>
#include <string>
#include <utility>

#include "cramq/log/records.h"

namespace cramq::exec {

// What a plan returned. A failed outcome carries the failure being propagated: it was logged once, by
// the task that raised it (TaskScope::fail); parents that do not handle it end Failed with the same id.
struct Outcome {
  bool ok = true;
  log::FailureId failure = 0;
  std::string failure_class;          // "ObjectNotFound", ...; empty when ok
  log::TermId result = log::kNoTerm;  // the value returned when ok (kNoTerm: nothing)

  static Outcome success(log::TermId result = log::kNoTerm) { return Outcome{true, 0, {}, result}; }
};

class [[nodiscard]] Plan {
 public:
  struct promise_type {
    Outcome value;
    std::coroutine_handle<> continuation;
    std::exception_ptr exception;

    Plan get_return_object() { return Plan(std::coroutine_handle<promise_type>::from_promise(*this)); }
    std::suspend_always initial_suspend() noexcept { return {}; }
    struct FinalAwaiter {
      bool await_ready() noexcept { return false; }
      // Symmetric transfer back to the awaiting plan; a fiber's root has none and returns to the
      // scheduler, which notices that the root is done.
      std::coroutine_handle<> await_suspend(std::coroutine_handle<promise_type> h) noexcept {
        std::coroutine_handle<> next = h.promise().continuation;
        return next ? next : std::noop_coroutine();
      }
      void await_resume() noexcept {}
    };
    FinalAwaiter final_suspend() noexcept { return {}; }
    void return_value(Outcome outcome) { value = std::move(outcome); }
    void unhandled_exception() { exception = std::current_exception(); }
  };
  using Handle = std::coroutine_handle<promise_type>;

  Plan() = default;
  explicit Plan(Handle handle) : handle_(handle) {}
  Plan(Plan&& other) noexcept : handle_(std::exchange(other.handle_, {})) {}
  Plan& operator=(Plan&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, {});
    }
    return *this;
  }
  Plan(const Plan&) = delete;
  Plan& operator=(const Plan&) = delete;
  ~Plan() { reset(); }

  Handle handle() const { return handle_; }
  bool done() const { return handle_ && handle_.done(); }
  // Destroys the frame (running the destructors of its live locals).
  void reset() {
    if (handle_) std::exchange(handle_, {}).destroy();
  }
  // The outcome of a finished plan; rethrows an exception that escaped it (a bug, never a plan failure).
  Outcome take_outcome() {
    if (handle_.promise().exception) std::rethrow_exception(handle_.promise().exception);
    return std::move(handle_.promise().value);
  }

  // Awaiting a plan starts it and resumes the awaiting plan when it finishes.
  bool await_ready() const noexcept { return false; }
  std::coroutine_handle<> await_suspend(std::coroutine_handle<> awaiting) noexcept {
    handle_.promise().continuation = awaiting;
    return handle_;
  }
  Outcome await_resume() { return take_outcome(); }

 private:
  Handle handle_;
};

}  // namespace cramq::exec
