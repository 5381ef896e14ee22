// The paper's four queries, compiled and run by the real `cramq query` on the committed sample logs
// (imported on the fly), against the reference answers of sample_logs/README.md. Those answers were
// computed from the decoded log records by the executor's test code (tests/exec/decoded_log.cpp),
// independently of the compiler, and SampleLogs.ReferenceAnswersMatchThisReadme pins them there.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli_runner.h"

namespace {

using cramq::testing::ProcessResult;
using cramq::testing::run_cramq;
using ::testing::ElementsAreArray;
using ::testing::IsEmpty;

constexpr const char* kQ1 =
    "NavigatedToGrasp(nav, obj) :- TaskGoal(nav, Achieve(Loc(Robot, loc))), Subtask+(grasp, nav), "
    "TaskGoal(grasp, Achieve(ObjectInHand(obj))). NavigatedToGrasp.";
constexpr const char* kQ2 =
    "GraspedGreen(obj) :- Task(t), TaskGoal(t, Achieve(ObjectInHand(obj))), TaskOutcome(t, Done), "
    "TaskEnd(t, te), DesignatorValueAt(d, obj, te), DesignatorPropertyAt(d, Color(Green), te). GraspedGreen.";
constexpr const char* kQ3 =
    "UnachievedGoalError(o) :- TopLevel(tt), Task(task), Subtask(tt, task), TaskGoal(task, o), "
    "TaskEnd(tt, t), not Holds(o, t). UnachievedGoalError.";
constexpr const char* kQ4 =
    "RobotAtFailure(task, cls, p) :- TaskFailureDescription(task, e), FailureClass(e, cls), "
    "TaskEnd(task, t), Holds(Loc(Robot, p), t). RobotAtFailure.";

// Splits one CSV line (RFC 4180 quoting, as `--format csv` writes it).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

// Runs `cramq query LOG --no-lib --format csv -e QUERY`; returns the data rows (header dropped).
std::vector<std::vector<std::string>> query_rows(const std::string& log, const std::string& query) {
  const ProcessResult run = run_cramq({"query", std::string(CRAMQ_SOURCE_DIR) + "/sample_logs/" + log,
                                       "--no-lib", "--format", "csv", "-e", query});
  EXPECT_EQ(run.exit_code, 0) << query << "\n" << run.describe();
  const std::string& out = run.out;
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(out);
  std::string line;
  bool header = true;
  while (std::getline(lines, line)) {
    if (header) {
      header = false;
      continue;
    }
    if (!line.empty()) rows.push_back(split_csv(line));
  }
  return rows;
}

// The sorted values of column `column` (0 is the episode).
std::vector<std::string> column_values(const std::vector<std::vector<std::string>>& rows,
                                       std::size_t column) {
  std::vector<std::string> values;
  for (const auto& row : rows) values.push_back(row.at(column));
  std::sort(values.begin(), values.end());
  return values;
}

// Q4 binds p to the symbolic place (`Loc(Robot, Counter)`) as well as to the pose sample; the README
// counts one row per failure, i.e. the pose rows.
std::vector<std::string> failure_classes_at_poses(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::string> classes;
  for (const auto& row : rows)
    if (row.at(3).rfind("Pose(", 0) == 0) classes.push_back(row.at(2));
  std::sort(classes.begin(), classes.end());
  return classes;
}

std::vector<std::string> repeated(const std::string& value, int times) {
  return std::vector<std::string>(static_cast<std::size_t>(times), value);
}

TEST(SampleLogQueries, CleanSetTableAnswersMatchTheReadme) {
  EXPECT_THAT(column_values(query_rows("set-table-clean.cramlog", kQ1), 2),
              ElementsAreArray({"Bowl1", "Cup1", "Plate1"}));
  EXPECT_THAT(column_values(query_rows("set-table-clean.cramlog", kQ2), 1),
              ElementsAreArray({"Bowl1", "Cup1"}));
  EXPECT_THAT(query_rows("set-table-clean.cramlog", kQ3), IsEmpty());
  EXPECT_THAT(query_rows("set-table-clean.cramlog", kQ4), IsEmpty());
}

TEST(SampleLogQueries, RecoveredFailuresAnswersMatchTheReadme) {
  EXPECT_THAT(column_values(query_rows("set-table-recovered.cramlog", kQ1), 2),
              ElementsAreArray({"Bowl1", "Bowl1", "Cup1", "Cup1", "Plate1", "Plate1"}));
  EXPECT_THAT(column_values(query_rows("set-table-recovered.cramlog", kQ2), 1),
              ElementsAreArray({"Bowl1", "Cup1"}));
  EXPECT_THAT(query_rows("set-table-recovered.cramlog", kQ3), IsEmpty());
  std::vector<std::string> expected = repeated("ManipulationFailed", 7);
  expected.push_back("NavigationFailed");
  expected.push_back("ObjectNotFound");
  expected.push_back("ObjectNotFound");
  EXPECT_THAT(failure_classes_at_poses(query_rows("set-table-recovered.cramlog", kQ4)),
              ElementsAreArray(expected));
}

TEST(SampleLogQueries, SameObjectTwiceBugLeavesExactlyTheFirstCupUnachieved) {
  EXPECT_THAT(column_values(query_rows("set-table-bug.cramlog", kQ1), 2),
              ElementsAreArray({"Bowl1", "Cup1", "Cup1", "Plate1"}));
  EXPECT_THAT(column_values(query_rows("set-table-bug.cramlog", kQ2), 1),
              ElementsAreArray({"Bowl1", "Cup1"}));
  EXPECT_THAT(column_values(query_rows("set-table-bug.cramlog", kQ3), 1),
              ElementsAreArray({"Achieve(ObjectPlacedAt(Cup1, Table))"}));
  EXPECT_THAT(query_rows("set-table-bug.cramlog", kQ4), IsEmpty());
}

TEST(SampleLogQueries, CleanTableFailsToFindTheButter) {
  EXPECT_THAT(column_values(query_rows("clean-table.cramlog", kQ1), 2),
              ElementsAreArray(repeated("Butter1", 4)));
  EXPECT_THAT(query_rows("clean-table.cramlog", kQ2), IsEmpty());
  EXPECT_THAT(column_values(query_rows("clean-table.cramlog", kQ3), 1),
              ElementsAreArray({"Achieve(ObjectPlacedAt(Butter1, Fridge))"}));
  EXPECT_THAT(failure_classes_at_poses(query_rows("clean-table.cramlog", kQ4)),
              ElementsAreArray(repeated("ObjectNotFound", 4)));
}

TEST(SampleLogQueries, CrashedEpisodeAnswersFromWhatWasSalvaged) {
  EXPECT_THAT(column_values(query_rows("set-table-crashed.cramlog", kQ1), 2),
              ElementsAreArray({"Cup1", "Plate1"}));
  EXPECT_THAT(column_values(query_rows("set-table-crashed.cramlog", kQ2), 1), ElementsAreArray({"Cup1"}));
  // The top-level task never ended, so TaskEnd(tt, t) has no answer.
  EXPECT_THAT(query_rows("set-table-crashed.cramlog", kQ3), IsEmpty());
  EXPECT_THAT(query_rows("set-table-crashed.cramlog", kQ4), IsEmpty());
}

}  // namespace

// The import records each outcome's share of the tasks (column_values), and the compiler passes a
// constant's share to SQLite's planner, which otherwise assumes every outcome is a third of the tasks.
TEST(SampleLogQueries, AnOutcomeConstantCarriesItsShareOfTheTasksIntoTheSql) {
  const ProcessResult run =
      run_cramq({"query", std::string(CRAMQ_SOURCE_DIR) + "/sample_logs/set-table-recovered.cramlog",
                 "--no-lib", "--sql", "-e", "Failed(t) :- TaskOutcome(t, Failed). Failed."});
  ASSERT_EQ(run.exit_code, 0) << run.describe();
  const std::string& out = run.out;
  // A share strictly between 0 and 1: this episode has failed tasks and others.
  const std::size_t at = out.find("likelihood(tk1.outcome = ?1, 0.");
  ASSERT_NE(at, std::string::npos) << out;
  EXPECT_EQ(out.find("likelihood(tk1.outcome = ?1, 0.000000"), std::string::npos) << out;
  // And the hint changes no answer: the failed tasks, as without it.
  const auto failed =
      query_rows("set-table-recovered.cramlog", "Failed(t) :- TaskOutcome(t, Failed). Failed.");
  EXPECT_FALSE(failed.empty());
  EXPECT_EQ(failed.size(),
            query_rows("set-table-recovered.cramlog", "Failed(t) :- TaskOutcome(t, o), o = Failed. Failed.")
                .size());
}
