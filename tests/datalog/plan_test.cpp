// "Speed, by construction" (issue 5): the paper's formulas, written as in the paper, compile to SQL
// whose plan seeks the closure table, the occasion interval index and the pose stream index: no full
// scan of occasions or poses, and at most one pass over tasks.
#include <gtest/gtest.h>

#include <cctype>
#include <map>
#include <sstream>

#include "kitchen_db.h"

namespace cramq::datalog::testing {
namespace {

struct PlanCounts {
  int task_scans = 0;
  int occasion_scans = 0;
  int pose_scans = 0;
  int closure_scans = 0;
};

// Plan lines name tables by the aliases the lowering gives them: tk* tasks, oc* occasions, ps* poses,
// tc* task_closure. A "SCAN" (with or without a covering index) reads the whole table.
PlanCounts count_scans(const std::string& plan) {
  PlanCounts c;
  std::istringstream in(plan);
  std::string line;
  // (No std::regex: GCC 12 warns inside it under the sanitizer build.)
  while (std::getline(in, line)) {
    std::size_t at = line.find("SCAN ");
    if (at == std::string::npos) continue;
    std::size_t b = at + 5, e = b;
    while (e < line.size() && (std::isalnum(static_cast<unsigned char>(line[e])) || line[e] == '_')) ++e;
    std::string name = line.substr(b, e - b);
    while (!name.empty() && std::isdigit(static_cast<unsigned char>(name.back()))) name.pop_back();
    const std::string& t = name;
    // The poses virtual table names its access after the index number: `INDEX 0:i` is a sample by
    // id, `INDEX 0:efln` the sample of one episode and frame that holds at a time (t <= T, t_end > T;
    // roles: src/store/pose_table.cpp). Only an access without an id or without both episode and
    // frame reads every sample.
    const std::size_t roles = line.find("VIRTUAL TABLE INDEX ");
    if (roles != std::string::npos) {
      const std::string r = line.substr(line.find(':', roles) + 1);
      const bool seek = r.find('i') != std::string::npos ||
                        (r.find('e') != std::string::npos && r.find('f') != std::string::npos);
      if (!seek && (t == "ps" || t == "poses")) ++c.pose_scans;
      continue;
    }
    if (t == "tk" || t == "tasks") ++c.task_scans;
    if (t == "oc" || t == "occasions") ++c.occasion_scans;
    if (t == "ps" || t == "poses") ++c.pose_scans;
    if (t == "tc" || t == "task_closure") ++c.closure_scans;
  }
  return c;
}

class PlanTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    {
      FixtureDb db(fixture_db_path("plans"));
      build_kitchen(db);
    }
    engine_ = open_engine(std::string(CRAMQ_BINARY_DIR) + "/test-dbs/plans.db").release();
  }
  static void TearDownTestSuite() { delete engine_; }
  std::string plan(const std::string& program) {
    auto r = engine_->explain(program, "<plan>", RunOptions{});
    EXPECT_TRUE(r.is_ok()) << r.status().message();
    return r.is_ok() ? *r : "";
  }
  static QueryEngine* engine_;
};
QueryEngine* PlanTest::engine_ = nullptr;

TEST_F(PlanTest, Q1NavigatedToGraspSeeksTheClosureTable) {
  std::string p = plan(
      "NavigatedToGrasp(nav, obj) :- TaskGoal(nav, Achieve(Loc(Robot, loc))), Subtask+(grasp, nav),"
      " TaskGoal(grasp, Achieve(ObjectInHand(obj))). ?- NavigatedToGrasp(nav, obj).");
  PlanCounts c = count_scans(p);
  EXPECT_LE(c.task_scans, 1) << p;
  EXPECT_EQ(c.closure_scans, 0) << p;
  EXPECT_NE(p.find("SEARCH tc"), std::string::npos) << p;
}

TEST_F(PlanTest, Q2GraspedGreenHasOnePassOverTasks) {
  std::string p = plan(
      "GraspedGreen(obj) :- Task(t), TaskGoal(t, Achieve(ObjectInHand(obj))), TaskOutcome(t, Done),"
      " TaskEnd(t, te), DesignatorValueAt(d, obj, te), DesignatorPropertyAt(d, Color(Green), te)."
      " ?- GraspedGreen(obj).");
  PlanCounts c = count_scans(p);
  EXPECT_LE(c.task_scans, 1) << p;
  EXPECT_EQ(c.occasion_scans, 0) << p;
}

TEST_F(PlanTest, Q3UnachievedGoalErrorNegationSeeksTheOccasionIndex) {
  std::string p = plan(
      "UnachievedGoalError(o) :- TopLevel(tt), Task(task), Subtask(tt, task), TaskGoal(task, o),"
      " TaskEnd(tt, t), not Holds(o, t). UnachievedGoalError.");
  PlanCounts c = count_scans(p);
  EXPECT_LE(c.task_scans, 1) << p;
  EXPECT_EQ(c.occasion_scans, 0) << p;
  EXPECT_NE(p.find("SEARCH oc"), std::string::npos) << p;
}

TEST_F(PlanTest, Q4RobotAtFailureSeeksThePoseStream) {
  std::string p = plan(
      "RobotAtFailure(task, cls, p) :- TaskFailureDescription(task, e), FailureClass(e, cls),"
      " TaskEnd(task, t), Holds(Loc(Robot, p), t). ?- RobotAtFailure(task, cls, p).");
  PlanCounts c = count_scans(p);
  EXPECT_LE(c.task_scans, 1) << p;
  EXPECT_EQ(c.occasion_scans, 0) << p;
  EXPECT_EQ(c.pose_scans, 0) << p;
  EXPECT_NE(p.find("VIRTUAL TABLE INDEX 0:efln"), std::string::npos) << p;
}

TEST_F(PlanTest, RobotLocationAtGivenTimesIsOneSeekPerTime) {
  std::string p = plan("At(1s). At(2s). At(70s). ?- At(t), Episode(e), Holds@e(Loc(Robot, p), t).");
  PlanCounts c = count_scans(p);
  EXPECT_EQ(c.pose_scans, 0) << p;
}

}  // namespace
// The rows after each literal of a rule's chosen order, as --explain prints them, are the distinct
// bindings there are: checked against the same literals asked as queries.
TEST_F(PlanTest, ExplainPrintsEachRulesOrderWithEstimatedAndActualRows) {
  std::string p = plan("Failing(t) :- Task(t), TaskOutcome(t, Failed). ?- Failing(t).");
  auto count = [&](const std::string& query) {
    auto r = engine_->run(query, "<count>", RunOptions{});
    EXPECT_TRUE(r.is_ok()) << r.status().message();
    return r.is_ok() ? static_cast<long long>(r->rows.size()) : -1;
  };
  const long long tasks = count("?- Task(t).");
  const long long failed = count("?- Task(t), TaskOutcome(t, Failed).");
  ASSERT_GT(tasks, failed);
  ASSERT_GT(failed, 0);
  const std::size_t rule = p.find("Failing(t) :- Task(t), TaskOutcome(t, Failed).   % <plan>:1:1");
  ASSERT_NE(rule, std::string::npos) << p;
  std::istringstream lines(p.substr(rule));
  std::string line;
  std::getline(lines, line);  // the rule
  std::getline(lines, line);  // the header
  EXPECT_NE(line.find("estimated"), std::string::npos) << p;
  EXPECT_NE(line.find("actual"), std::string::npos) << p;
  std::map<std::string, long long> actual;
  for (int i = 0; i < 2 && std::getline(lines, line); ++i) {
    std::istringstream fields(line);
    std::string position, literal, estimated;
    long long rows = -1;
    fields >> position >> literal;
    if (literal.back() != ')') {  // TaskOutcome(t, Failed): two words
      std::string rest;
      fields >> rest;
      literal += " " + rest;
    }
    fields >> estimated >> rows;
    actual[literal] = rows;
  }
  ASSERT_EQ(actual.size(), 2u) << p;
  // Whichever comes first, the rows after both are the failed tasks; Task(t) first has every task.
  const std::size_t task_first = p.find("1  Task(t)", rule);
  const std::size_t outcome_first = p.find("2  TaskOutcome(t, Failed)", rule);
  if (task_first < outcome_first) {
    EXPECT_EQ(actual.at("Task(t)"), tasks) << p;
    EXPECT_EQ(actual.at("TaskOutcome(t, Failed)"), failed) << p;
  } else {
    EXPECT_EQ(actual.at("TaskOutcome(t, Failed)"), failed) << p;
    EXPECT_EQ(actual.at("Task(t)"), failed) << p;
  }
}

}  // namespace cramq::datalog::testing
