// Answers of the paper's queries and of every built-in on the hand-built kitchen trace.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kitchen_db.h"

namespace cramq::datalog::testing {
namespace {

using ::testing::ElementsAre;

class AnswerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = std::make_unique<FixtureDb>(
        fixture_db_path(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    kitchen_ = build_kitchen(*db_);
    db_.reset();  // commit and close
    engine_ = open_engine(path());
    ASSERT_NE(engine_, nullptr);
  }
  std::string path() const {
    return std::string(CRAMQ_BINARY_DIR) + "/test-dbs/" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".db";
  }
  std::vector<std::string> q(const std::string& program) { return answers(*engine_, program); }
  std::string task(std::int64_t id) { return "Task#" + std::to_string(id); }

  std::unique_ptr<FixtureDb> db_;
  Kitchen kitchen_;
  std::unique_ptr<QueryEngine> engine_;
};

TEST_F(AnswerTest, PaperQ1NavigatedToGraspUsesTheClosure) {
  EXPECT_THAT(q("NavigatedToGrasp(nav, obj) :- TaskGoal(nav, Achieve(Loc(Robot, loc))), Subtask+(grasp, nav),"
                "  TaskGoal(grasp, Achieve(ObjectInHand(obj)))."
                "?- NavigatedToGrasp(nav, obj)."),
              ElementsAre("ep-1 | " + task(kitchen_.navigate) + " | Cup1"));
}

TEST_F(AnswerTest, PaperQ2GraspedGreenFollowsTheEquateChain) {
  EXPECT_THAT(q("GraspedGreen(obj) :- Task(t), TaskGoal(t, Achieve(ObjectInHand(obj))), TaskOutcome(t, Done),"
                "  TaskEnd(t, te), DesignatorValueAt(d, obj, te), DesignatorPropertyAt(d, Color(Green), te)."
                "?- GraspedGreen(obj)."),
              ElementsAre("ep-1 | Cup1"));
}

TEST_F(AnswerTest, PaperQ3UnachievedGoalError) {
  EXPECT_THAT(q("UnachievedGoalError(o) :- TopLevel(tt), Task(task), Subtask(tt, task),"
                "  TaskGoal(task, o), TaskEnd(tt, t), not Holds(o, t)."
                "UnachievedGoalError."),
              ElementsAre("ep-1 | Achieve(ObjectInHand(Bowl1))", "ep-2 | Achieve(ObjectInHand(Cup1))"));
}

TEST_F(AnswerTest, PaperQ4RobotAtFailureReadsThePoseStream) {
  EXPECT_THAT(q("RobotAtFailure(task, cls, p) :- TaskFailureDescription(task, e), FailureClass(e, cls),"
                "  TaskEnd(task, t), Holds(Loc(Robot, p), t)."
                "?- RobotAtFailure(task, cls, p)."),
              ElementsAre("ep-1 | " + task(kitchen_.grasp_bowl) +
                              " | ManipulationFailed | Pose(3.0, 4.0, 0.0, 0.707107, 0.0, 0.0, 0.707107)",
                          "ep-2 | " + task(kitchen_.grasp_cup2) +
                              " | ObjectNotFound | Pose(9.0, 9.0, 0.0, 1.0, 0.0, 0.0, 0.0)"));
}

TEST_F(AnswerTest, CrossEpisodeGoalFailedInOneSucceededInAnother) {
  EXPECT_THAT(
      q("?- TaskGoal@e1(t1, g), TaskOutcome@e1(t1, Failed), TaskGoal@e2(t2, g), TaskOutcome@e2(t2, Done),"
        "   EpisodeName(e1, n1), EpisodeName(e2, n2), t1 != t2, TaskName@e1(t1, Grasp)."),
      ElementsAre("- | ep-2 | " + task(kitchen_.grasp_cup2) + " | Achieve(ObjectInHand(Cup1)) | ep-1 | " +
                  task(kitchen_.grasp_cup) + " | ep-2 | ep-1"));
}

TEST_F(AnswerTest, AggregateCountsEpisodes) {
  EXPECT_THAT(q("Failing(g, count(e)) :- TaskGoal@e(t, g), TaskOutcome@e(t, Failed). ?- Failing(g, n)."),
              ElementsAre("- | Achieve(ObjectInHand(Bowl1)) | 1", "- | Achieve(ObjectInHand(Cup1)) | 1",
                          "- | Achieve(TableSet) | 1"));
}

TEST_F(AnswerTest, AggregatesGroupPerEpisode) {
  EXPECT_THAT(
      q("Stats(count(t), min(d), max(d)) :- TaskStart(t, s), TaskEnd(t, e), d = e - s. ?- Stats(n, lo, hi)."),
      ElementsAre("ep-1 | 5 | 4.000s | 100.000s", "ep-2 | 2 | 28.000s | 40.000s"));
}

// median: the middle value, or the mean of the two middle ones (Grasp: 10 s, 15 s, 28 s; SetTable:
// 40 s and 100 s), across episodes here.
TEST_F(AnswerTest, MedianAggregate) {
  EXPECT_THAT(q("M(name, median(d), count(t)) :- TaskName@e(t, name), TaskStart@e(t, s), TaskEnd@e(t, f), "
                "d = f - s. ?- M(name, m, n)."),
              ElementsAre("- | Grasp | 15.000s | 3", "- | Navigate | 4.000s | 1",
                          "- | PickAndPlace | 49.000s | 1", "- | SetTable | 70.000s | 2"));
  EXPECT_THAT(q("W(median(x)) :- X(x). X(1). X(2). X(10). X(11). ?- W(m)."),
              ElementsAre("- | 6.0"));  // a real: (2 + 10) / 2
}

TEST_F(AnswerTest, HoldsAtTimeDuringAndThroughout) {
  EXPECT_THAT(q("?- Holds(ObjectInHand(o), 30s)."), ElementsAre("ep-1 | Cup1"));
  EXPECT_THAT(q("?- Holds(Achieve(ObjectInHand(o)), 30s)."), ElementsAre("ep-1 | Cup1"));
  EXPECT_THAT(q("?- Holds(ObjectInHand(o), During(0s, 21s))."), ElementsAre("ep-1 | Cup1"));
  EXPECT_THAT(q("?- Holds(ObjectInHand(o), During(0s, 20s))."), ElementsAre());
  EXPECT_THAT(q("?- Holds(ObjectInHand(o), Throughout(21s, 44s))."), ElementsAre("ep-1 | Cup1"));
  EXPECT_THAT(q("?- Holds(ObjectInHand(o), Throughout(19s, 44s))."), ElementsAre());
}

// #14 item 8: the edges of a range. An instant (t1 = t2, a task that took no time) asks what held at
// that moment: During, Throughout and Holds at the time agree at every second of the episode, the
// interval's first and last moments included; a reversed range holds nothing.
TEST_F(AnswerTest, DuringAndThroughoutOfAnInstantAreHoldsAtItAndReversedRangesHoldNothing) {
  std::size_t held = 0;
  for (int second = 0; second <= 80; ++second) {
    const std::string t = std::to_string(second) + "s";
    const auto at = q("?- Holds(ObjectInHand(o), " + t + ").");
    held += at.size();
    EXPECT_EQ(q("?- Holds(ObjectInHand(o), During(" + t + ", " + t + "))."), at) << t;
    EXPECT_EQ(q("?- Holds(ObjectInHand(o), Throughout(" + t + ", " + t + "))."), at) << t;
  }
  EXPECT_GT(held, 0u);
  EXPECT_THAT(q("?- Holds(ObjectInHand(o), During(20s, 20s))."), ElementsAre("ep-1 | Cup1"));  // its start
  EXPECT_THAT(q("?- Holds(ObjectInHand(o), During(19s, 19s))."), ElementsAre());
  EXPECT_THAT(q("?- Holds(ObjectInHand(o), During(30s, 25s))."), ElementsAre());
  EXPECT_THAT(q("?- Holds(ObjectInHand(o), Throughout(30s, 25s))."), ElementsAre());
  // One nanosecond of range past the start is still inside; the interval's own end is not.
  EXPECT_THAT(q("?- Holds(ObjectInHand(o), During(19999999999ns, 20000000001ns))."),
              ElementsAre("ep-1 | Cup1"));
}

TEST_F(AnswerTest, HoldsTaskStatus) {
  EXPECT_THAT(q("?- TaskName(t, Navigate), Holds(TaskStatus(t, s), 8s)."),
              ElementsAre("ep-1 | " + task(kitchen_.navigate) + " | Active"));
  EXPECT_THAT(q("?- TaskName(t, Navigate), Holds(TaskStatus(t, s), 11s)."),
              ElementsAre("ep-1 | " + task(kitchen_.navigate) + " | Done"));
}

TEST_F(AnswerTest, HoldsLocReadsOccasionsAndPoses) {
  EXPECT_THAT(q("?- Holds(Loc(Robot, p), 12s)."),
              ElementsAre("ep-1 | Counter", "ep-1 | Pose(0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)",
                          "ep-2 | Pose(9.0, 9.0, 0.0, 1.0, 0.0, 0.0, 0.0)"));
  // Samples starting at 0s, 30s and 55s overlap [29s, 56s), and so does the Loc(Robot, Counter) occasion.
  EXPECT_THAT(q("?- EpisodeName(e, \"ep-1\"), Holds@e(Loc(Robot, p), During(29s, 56s))."),
              ::testing::SizeIs(4));
}

TEST_F(AnswerTest, PoseFunctions) {
  EXPECT_THAT(q("?- Holds(Loc(Robot, p), 60s), Holds(Loc(Robot, q), 40s), Distance(p, q, d),"
                " PositionX(p, x), Yaw(p, a), a > 1.5, a < 1.6."),
              ElementsAre("ep-1 | Pose(3.0, 4.0, 0.0, 0.707107, 0.0, 0.0, 0.707107) | Pose(1.0, "
                          "2.0, 0.0, 1.0, 0.0, 0.0, 0.0) | 2.8284271247461903 | 3.0 | 1.5707963267948963"));
  EXPECT_THAT(q("?- Holds(Loc(Robot, p), 60s), Holds(Loc(Robot, q), 40s), Within(p, q, 3.0)."),
              ::testing::SizeIs(2));
  EXPECT_THAT(
      q("?- Holds(Loc(Robot, p), 60s), Holds(Loc(Robot, q), 40s), Within(p, q, 2.0)."),
      ElementsAre(
          "ep-2 | Pose(9.0, 9.0, 0.0, 1.0, 0.0, 0.0, 0.0) | Pose(9.0, 9.0, 0.0, 1.0, 0.0, 0.0, 0.0)"));
}

TEST_F(AnswerTest, TaskBuiltins) {
  std::string g = task(kitchen_.grasp_cup);
  EXPECT_THAT(q("?- TaskName(t, Grasp), TaskOutcome(t, Done), TaskStart(t, s), TaskEnd(t, e)."),
              ElementsAre("ep-1 | " + g + " | 5.000s | 20.000s"));
  EXPECT_THAT(q("?- TopLevel(t), TaskName(t, n)."),
              ElementsAre("ep-1 | " + task(kitchen_.set_table) + " | SetTable",
                          "ep-2 | Task#" + std::to_string(kitchen_.grasp_cup2 - 1) + " | SetTable"));
  EXPECT_THAT(q("?- Subtask(p, "
                "t), TaskName(t, Navigate), TaskName(p, n)."),
              ElementsAre("ep-1 | " + g + " | " + task(kitchen_.navigate) + " | Grasp"));
  EXPECT_THAT(q("?- Subtask+(a, t), TaskName(t, Navigate)."), ::testing::SizeIs(3));
}

TEST_F(AnswerTest, FailureBuiltins) {
  EXPECT_THAT(
      q("?- TaskFailureDescription(t, e), FailureClass(e, ManipulationFailed), FailureAttribute(e, n, v)."),
      ElementsAre("ep-1 | " + task(kitchen_.grasp_bowl) + " | Failure#" +
                  std::to_string(kitchen_.failure_bowl) + " | Object | Bowl1"));
}

TEST_F(AnswerTest, FluentsEventsAndDesignators) {
  EXPECT_THAT(q("?- FluentValueAt(GripperState, v, 25s)."), ElementsAre("ep-1 | Closed"));
  EXPECT_THAT(q("?- Occurs(PickUp(o), t)."), ElementsAre("ep-1 | Cup1 | 20.000s"));
  EXPECT_THAT(q("?- DesignatorEqual(d1, d2), d1 != d2."), ::testing::SizeIs(2));
  EXPECT_THAT(q("?- DesignatorValueAt(d, v, 16s)."), ElementsAre("ep-1 | Desig#1 | Cup1"));
  // Before the equate only d1's own description counts.
  EXPECT_THAT(q("?- DesignatorPropertyAt(d, Color(c), 10s)."), ElementsAre());
  EXPECT_THAT(q("?- DesignatorPropertyAt(Cup1, Color(c), 16s)."), ElementsAre("ep-1 | Green"));
  // A designator read by DesignatorValueAt: its own chain, in its own episode only.
  EXPECT_THAT(q("?- DesignatorValueAt(d, Cup1, 16s), DesignatorPropertyAt(d, Color(c), 16s)."),
              ElementsAre("ep-1 | Desig#1 | Green"));
  EXPECT_THAT(
      q("?- DesignatorValueAt@e1(d, Cup1, 16s), DesignatorPropertyAt@e2(d, Color(c), 16s), e1 != e2."),
      ElementsAre());
  // An unbound first argument ranges over designators and the objects they resolved to, so that an
  // object bound by another literal matches wherever the planner puts this one.
  EXPECT_THAT(q("?- DesignatorPropertyAt(x, Color(c), 16s)."),
              ElementsAre("ep-1 | Cup1 | Green", "ep-1 | Desig#1 | Green", "ep-1 | Desig#2 | Green"));
  EXPECT_THAT(q("?- Occurs(PickUp(o), _), DesignatorPropertyAt(o, Color(c), 16s)."),
              ElementsAre("ep-1 | Cup1 | Green"));
  EXPECT_THAT(q("?- DesignatorPropertyAt(o, Color(c), 16s), Occurs(PickUp(o), _)."),
              ElementsAre("ep-1 | Cup1 | Green"));
}

TEST_F(AnswerTest, NegationAndComparisons) {
  EXPECT_THAT(q("?- TaskName(t, Grasp), not TaskFailureDescription(t, _)."),
              ElementsAre("ep-1 | " + task(kitchen_.grasp_cup)));
  EXPECT_THAT(q("?- TaskStart(t, s), TaskEnd(t, e), e - s > 30s, e - s <= 50s."),
              ElementsAre("ep-1 | " + task(kitchen_.pick_place) + " | 1.000s | 50.000s",
                          "ep-2 | Task#" + std::to_string(kitchen_.grasp_cup2 - 1) + " | 0.000s | 40.000s"));
}

TEST_F(AnswerTest, InlineFactsJoinTraceAtoms) {
  EXPECT_THAT(q("Fragile(Cup1). Fragile(Glass9). ?- Fragile(o), Holds(ObjectInHand(o), t), TaskEnd(x, t)."),
              ElementsAre("ep-1 | Cup1 | 20.000s | " + task(kitchen_.grasp_cup)));
}

TEST_F(AnswerTest, EpisodesAreNamedAndQueryable) {
  EXPECT_THAT(q("?- Episode(e), EpisodeName(e, n)."), ElementsAre("- | ep-1 | ep-1", "- | ep-2 | ep-2"));
}

}  // namespace
}  // namespace cramq::datalog::testing
