// The plan runtime on its own: small plans written for the test, logged through a real Writer and read
// back with the Reader.
#include "cramq/exec/runtime.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>

#include "decoded_log.h"

namespace cramq::exec {
namespace {

using testing::decode_log;
using testing::DecodedLog;

class RuntimeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (std::filesystem::temp_directory_path() /
             ("cramq_runtime_" +
              std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".cramlog"))
                .string();
    log::WriterOptions options;
    options.path = path_;
    auto writer = log::Writer::open(options, log::EpisodeInfo{});
    ASSERT_TRUE(writer.is_ok()) << writer.status().to_string();
    writer_ = std::move(*writer);
    runtime_ = std::make_unique<Runtime>(*writer_);
  }
  void TearDown() override { std::filesystem::remove(path_); }

  DecodedLog finish() {
    runtime_.reset();
    EXPECT_TRUE(writer_->close().is_ok());
    return decode_log(path_);
  }
  static const testing::DecodedTask& named(const DecodedLog& d, const std::string& name) {
    for (const auto& [id, t] : d.tasks) {
      if (t.name == name) return t;
    }
    static testing::DecodedTask none;
    ADD_FAILURE() << "no task " << name;
    return none;
  }

  std::string path_;
  std::unique_ptr<log::Writer> writer_;
  std::unique_ptr<Runtime> runtime_;
};

Plan wait(Runtime& rt, std::string name, TimeNs duration) {
  TaskScope task(rt, name);
  co_await rt.sleep(duration);
  co_return task.done();
}

Plan fail_after(Runtime& rt, std::string name, TimeNs duration) {
  TaskScope task(rt, name);
  co_await rt.sleep(duration);
  co_return task.fail("ManipulationFailed", {{"Object", rt.atom("Cup1")}});
}

Plan sequence(Runtime& rt) {
  TaskScope task(rt, "root");
  co_await wait(rt, "first", 2 * kNanosPerSecond);
  co_await wait(rt, "second", 3 * kNanosPerSecond);
  co_return task.done(rt.atom("Finished"));
}

TEST_F(RuntimeTest, SequentialSubtasksAdvanceTheSimulatedClock) {
  Result<Outcome> out = runtime_->run(sequence(*runtime_));
  ASSERT_TRUE(out.is_ok()) << out.status().to_string();
  EXPECT_TRUE(out->ok);
  EXPECT_EQ(runtime_->now(), 5 * kNanosPerSecond);
  DecodedLog d = finish();
  const auto& root = named(d, "root");
  const auto& first = named(d, "first");
  const auto& second = named(d, "second");
  EXPECT_EQ(first.parent, root.id);
  EXPECT_EQ(second.parent, root.id);
  EXPECT_EQ(first.end, 2 * kNanosPerSecond);
  EXPECT_EQ(second.begin, 2 * kNanosPerSecond);
  EXPECT_EQ(root.end, 5 * kNanosPerSecond);
  EXPECT_EQ(root.outcome, log::TaskStatus::kDone);
}

Plan race(Runtime& rt, TimeNs fast, TimeNs slow) {
  TaskScope task(rt, "race");
  std::vector<Plan> branches;
  branches.push_back(wait(rt, "slow", slow));
  branches.push_back(wait(rt, "fast", fast));
  auto join = rt.pursue(std::move(branches));
  JoinResult r = co_await join;
  EXPECT_EQ(r.decided_by, 1u);
  EXPECT_TRUE(r.evaporated[0]);
  co_return task.done();
}

TEST_F(RuntimeTest, PursueEndsWithTheFirstBranchAndEvaporatesTheOthers) {
  ASSERT_TRUE(runtime_->run(race(*runtime_, kNanosPerSecond, 4 * kNanosPerSecond)).is_ok());
  DecodedLog d = finish();
  const auto& slow = named(d, "slow");
  const auto& fast = named(d, "fast");
  EXPECT_EQ(fast.outcome, log::TaskStatus::kDone);
  EXPECT_EQ(slow.outcome, log::TaskStatus::kEvaporated);
  EXPECT_EQ(slow.end, kNanosPerSecond);  // evaporated when the winner ended, not when it would have
  EXPECT_EQ(slow.parent, named(d, "race").id);
  EXPECT_EQ(named(d, "race").end, kNanosPerSecond);
}

Plan nested_slow(Runtime& rt) {
  TaskScope task(rt, "outer-slow");
  co_await wait(rt, "inner-slow", 10 * kNanosPerSecond);
  co_return task.done();
}

Plan race_nested(Runtime& rt) {
  TaskScope task(rt, "race");
  std::vector<Plan> branches;
  branches.push_back(nested_slow(rt));
  branches.push_back(wait(rt, "fast", kNanosPerSecond));
  auto join = rt.pursue(std::move(branches));
  co_await join;
  co_await wait(rt, "after", kNanosPerSecond);
  co_return task.done();
}

TEST_F(RuntimeTest, EvaporationEndsNestedSubtasksInnermostFirst) {
  ASSERT_TRUE(runtime_->run(race_nested(*runtime_)).is_ok());
  EXPECT_EQ(runtime_->now(), 2 * kNanosPerSecond);  // the slow branch's wake-up at 10 s never ran
  DecodedLog d = finish();
  EXPECT_EQ(named(d, "outer-slow").outcome, log::TaskStatus::kEvaporated);
  EXPECT_EQ(named(d, "inner-slow").outcome, log::TaskStatus::kEvaporated);
  EXPECT_EQ(named(d, "inner-slow").end, kNanosPerSecond);
  EXPECT_EQ(named(d, "after").parent, named(d, "race").id);
  // The task_end of the inner task comes first in the file.
  std::size_t inner = 0, outer = 0;
  for (std::size_t i = 0; i < d.record_lines.size(); ++i) {
    if (d.record_lines[i].rfind("task_end " + std::to_string(named(d, "inner-slow").id) + " ", 0) == 0)
      inner = i;
    if (d.record_lines[i].rfind("task_end " + std::to_string(named(d, "outer-slow").id) + " ", 0) == 0)
      outer = i;
  }
  EXPECT_LT(inner, outer);
}

Plan par_with_failure(Runtime& rt) {
  TaskScope task(rt, "both");
  std::vector<Plan> branches;
  branches.push_back(wait(rt, "long", 5 * kNanosPerSecond));
  branches.push_back(fail_after(rt, "breaks", 2 * kNanosPerSecond));
  auto join = rt.par(std::move(branches));
  JoinResult r = co_await join;
  if (!r.ok) co_return task.propagate(r.outcomes[r.decided_by]);
  co_return task.done();
}

TEST_F(RuntimeTest, ParFailsWithTheFailingBranchAndEvaporatesTheRest) {
  Result<Outcome> out = runtime_->run(par_with_failure(*runtime_));
  ASSERT_TRUE(out.is_ok());
  EXPECT_FALSE(out->ok);
  EXPECT_EQ(out->failure_class, "ManipulationFailed");
  DecodedLog d = finish();
  EXPECT_EQ(named(d, "long").outcome, log::TaskStatus::kEvaporated);
  EXPECT_EQ(named(d, "breaks").outcome, log::TaskStatus::kFailed);
  EXPECT_EQ(named(d, "both").outcome, log::TaskStatus::kFailed);
  ASSERT_EQ(d.failures.size(), 1u);  // logged once, by the task that raised it
  EXPECT_EQ(d.failures[0].task, named(d, "breaks").id);
  EXPECT_EQ(d.failures[0].attributes.at("Object"), "Cup1");
  EXPECT_EQ(d.failures[0].t, 2 * kNanosPerSecond);
}

Plan par_all(Runtime& rt) {
  TaskScope task(rt, "both");
  std::vector<Plan> branches;
  branches.push_back(wait(rt, "a", 3 * kNanosPerSecond));
  branches.push_back(wait(rt, "b", kNanosPerSecond));
  auto join = rt.par(std::move(branches));
  JoinResult r = co_await join;
  EXPECT_TRUE(r.ok);
  co_return task.done();
}

TEST_F(RuntimeTest, ParWaitsForEveryBranch) {
  ASSERT_TRUE(runtime_->run(par_all(*runtime_)).is_ok());
  EXPECT_EQ(runtime_->now(), 3 * kNanosPerSecond);
  DecodedLog d = finish();
  EXPECT_EQ(named(d, "a").outcome, log::TaskStatus::kDone);
  EXPECT_EQ(named(d, "b").outcome, log::TaskStatus::kDone);
  EXPECT_EQ(named(d, "both").end, 3 * kNanosPerSecond);
}

Plan beliefs(Runtime& rt) {
  TaskScope task(rt, "beliefs");
  const log::TermId visible = rt.compound("ObjectVisible", {rt.atom("Cup1")});
  rt.occasion_begin(visible);
  rt.occasion_begin(visible);  // already holds: not logged again
  rt.fluent("gripper-state", rt.atom("Open"));
  co_await rt.sleep(kNanosPerSecond);
  rt.fluent("gripper-state", rt.atom("Open"));  // unchanged: not logged
  rt.fluent("gripper-state", rt.atom("Closed"));
  rt.occasion_end(visible);
  rt.occasion_end(visible);
  co_return task.done();
}

TEST_F(RuntimeTest, OccasionsAndFluentsAreLoggedOnlyWhenTheyChange) {
  ASSERT_TRUE(runtime_->run(beliefs(*runtime_)).is_ok());
  DecodedLog d = finish();
  ASSERT_EQ(d.occasions["ObjectVisible(Cup1)"].size(), 1u);
  EXPECT_EQ(d.occasions["ObjectVisible(Cup1)"][0].begin, 0);
  EXPECT_EQ(d.occasions["ObjectVisible(Cup1)"][0].end, kNanosPerSecond);
  ASSERT_EQ(d.fluents["gripper-state"].size(), 2u);
  EXPECT_EQ(d.fluents["gripper-state"][1], (std::pair<TimeNs, std::string>{kNanosPerSecond, "Closed"}));
}

TEST_F(RuntimeTest, SamplerRunsAtItsPeriodUpToTheEnd) {
  std::vector<TimeNs> samples;
  runtime_->set_sampler(kNanosPerSecond / 2, [&](TimeNs t) { samples.push_back(t); });
  ASSERT_TRUE(runtime_->run(sequence(*runtime_)).is_ok());
  ASSERT_EQ(samples.size(), 11u);  // 0, 0.5, ..., 5.0
  EXPECT_EQ(samples.back(), 5 * kNanosPerSecond);
  finish();
}

}  // namespace
}  // namespace cramq::exec
