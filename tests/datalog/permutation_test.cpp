// #13 items 1-2: the order in which a rule body is written does not decide its plan. On a log where
// every episode has objects of its own (written as JSON Lines, converted and imported by the real
// importer, statistics included), every permutation of the paper's Q1-Q3 bodies gives the same answers
// in about the same SQLite VM steps (deterministic, so this is no timing assertion). Before the planning
// pass, the paper's order of Q1 took VM steps quadratic in the grasps of an episode.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "cramq/datalog/engine.h"
#include "cramq/log/jsonl.h"
#include "cramq/store/database.h"
#include "cramq/store/importer.h"
#include "kitchen_db.h"

namespace cramq::datalog {
namespace {

namespace fs = std::filesystem;

std::string goal(const std::string& inner) {
  return "{\"functor\":\"Achieve\",\"args\":[" + inner + "]}";
}
std::string compound(const std::string& functor, const std::string& args) {
  return "{\"functor\":\"" + functor + "\",\"args\":[" + args + "]}";
}

// One episode: a top-level set-table task with `grasps` grasp tasks, each on an object of this
// episode only, each with a navigate subtask (and a move-base below it); every third object is green;
// the last grasp's object is put down again before the episode ends (UnachievedGoalError fires).
std::string episode_jsonl(int episode, int grasps) {
  std::ostringstream out;
  char uuid[64];
  std::snprintf(uuid, sizeof uuid, "00000000-0000-4000-8000-%012d", episode + 1);
  out << "{\"type\":\"header\",\"format\":\"1.0\",\"uuid\":\"" << uuid
      << "\",\"wall_clock_start_ns\":1765589012000000000,\"metadata\":{\"name\":\"ep" << episode << "\"}}\n";
  std::int64_t t = 0;
  out << "{\"type\":\"task_begin\",\"t\":0,\"task\":1,\"parent\":0,\"name\":\"set-table\",\"goal\":null}\n";
  int task = 2;
  for (int i = 0; i < grasps; ++i) {
    const std::string obj = "\"Obj" + std::to_string(episode) + "_" + std::to_string(i) + "\"";
    const std::string place = "\"Place" + std::to_string(episode) + "_" + std::to_string(i) + "\"";
    const int g = task, nav = task + 1, move = task + 2, d = i + 1;
    task += 3;
    t += 100;
    out << "{\"type\":\"designator_create\",\"t\":" << t << ",\"designator\":" << d
        << ",\"designator_type\":\"object\",\"properties\":["
        << compound("Color", i % 3 == 0 ? "\"Green\"" : "\"Red\"") << "]}\n";
    out << "{\"type\":\"task_begin\",\"t\":" << t << ",\"task\":" << g
        << ",\"parent\":1,\"name\":\"grasp\",\"goal\":" << goal(compound("ObjectInHand", obj)) << "}\n";
    out << "{\"type\":\"task_begin\",\"t\":" << t + 1 << ",\"task\":" << nav << ",\"parent\":" << g
        << ",\"name\":\"navigate\",\"goal\":" << goal(compound("Loc", "\"Robot\"," + place)) << "}\n";
    out << "{\"type\":\"task_begin\",\"t\":" << t + 2 << ",\"task\":" << move << ",\"parent\":" << nav
        << ",\"name\":\"move-base\",\"goal\":null}\n";
    out << "{\"type\":\"occasion_begin\",\"t\":" << t + 3
        << ",\"occasion\":" << compound("Loc", "\"Robot\"," + place) << "}\n";
    out << "{\"type\":\"task_end\",\"t\":" << t + 4 << ",\"task\":" << move
        << ",\"outcome\":\"Done\",\"result\":null}\n";
    out << "{\"type\":\"task_end\",\"t\":" << t + 5 << ",\"task\":" << nav
        << ",\"outcome\":\"Done\",\"result\":null}\n";
    out << "{\"type\":\"occasion_end\",\"t\":" << t + 6
        << ",\"occasion\":" << compound("Loc", "\"Robot\"," + place) << "}\n";
    out << "{\"type\":\"designator_resolve\",\"t\":" << t + 7 << ",\"designator\":" << d
        << ",\"value\":" << obj << "}\n";
    out << "{\"type\":\"occasion_begin\",\"t\":" << t + 8 << ",\"occasion\":" << compound("ObjectInHand", obj)
        << "}\n";
    out << "{\"type\":\"task_end\",\"t\":" << t + 9 << ",\"task\":" << g
        << ",\"outcome\":\"Done\",\"result\":null}\n";
    if (i == grasps - 1)
      out << "{\"type\":\"occasion_end\",\"t\":" << t + 10
          << ",\"occasion\":" << compound("ObjectInHand", obj) << "}\n";
  }
  out << "{\"type\":\"task_end\",\"t\":" << t + 50 << ",\"task\":1,\"outcome\":\"Done\",\"result\":null}\n";
  return out.str();
}

class PermutationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("cramq_permutations_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    db_path_ = (dir_ / "episodes.db").string();
    auto db = store::Database::open(db_path_, store::OpenMode::kCreate);
    ASSERT_TRUE(db) << db.status().message();
    for (int e = 0; e < kEpisodes; ++e) {
      std::istringstream in(episode_jsonl(e, kGrasps));
      const std::string log = (dir_ / ("ep" + std::to_string(e) + ".cramlog")).string();
      auto converted = log::convert_jsonl(in, "ep.jsonl", log);
      ASSERT_TRUE(converted) << converted.status().message();
      auto imported = store::import_log(**db, log);
      ASSERT_TRUE(imported) << imported.status().message();
    }
    ASSERT_TRUE((*db)->update_planner_statistics());
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  // Runs `head :- body` for every permutation of `body`; all answers must agree, and the VM steps of
  // the worst permutation stay within `factor` of the best.
  static void expect_order_free(const std::string& head, std::vector<std::string> body, double factor,
                                std::size_t expected_rows) {
    auto engine = cramq::datalog::testing::open_engine_at(db_path_, EngineOptions{});
    ASSERT_TRUE(engine) << engine.status().message();
    std::vector<std::size_t> order(body.size());
    std::iota(order.begin(), order.end(), 0);
    std::int64_t best = INT64_MAX, worst = 0;
    std::string worst_program, first_answer;
    do {
      std::string program = head + " :- ";
      for (std::size_t i = 0; i < order.size(); ++i) program += (i ? ", " : "") + body[order[i]];
      program += ".\n?- " + head + ".";
      auto r = (*engine)->run(program, "<permutation>", RunOptions{}, nullptr);
      ASSERT_TRUE(r) << program << "\n" << r.status().message();
      std::string answer;
      for (const auto& row : r->rows)
        for (const auto& v : row) answer += v.text + "|";
      if (first_answer.empty()) {
        first_answer = answer;
        EXPECT_EQ(r->rows.size(), expected_rows) << program;
      }
      EXPECT_EQ(answer, first_answer) << program;
      best = std::min<std::int64_t>(best, r->vm_steps);
      if (r->vm_steps > worst) {
        worst = r->vm_steps;
        worst_program = program;
      }
    } while (std::next_permutation(order.begin(), order.end()));
    EXPECT_LE(static_cast<double>(worst), factor * static_cast<double>(best))
        << "best " << best << " VM steps, worst " << worst << ": " << worst_program;
  }

  static constexpr int kEpisodes = 3;
  static constexpr int kGrasps = 60;
  static fs::path dir_;
  static std::string db_path_;
};

fs::path PermutationTest::dir_;
std::string PermutationTest::db_path_;

TEST_F(PermutationTest, NavigatedToGraspAsTheIssueWritesIt) {
  expect_order_free("N(task, obj)",
                    {"Task(task)", "TaskGoal(task, Achieve(Loc(Robot, loc)))", "Task(super)",
                     "Subtask+(super, task)", "TaskGoal(super, Achieve(ObjectInHand(obj)))"},
                    1.5, kEpisodes * kGrasps);
}

TEST_F(PermutationTest, PaperQ1NavigatedToGrasp) {
  expect_order_free("N(nav, obj)",
                    {"TaskGoal(nav, Achieve(Loc(Robot, loc)))", "Subtask+(grasp, nav)",
                     "TaskGoal(grasp, Achieve(ObjectInHand(obj)))"},
                    1.5, kEpisodes * kGrasps);
}

TEST_F(PermutationTest, PaperQ2GraspedGreen) {
  expect_order_free(
      "G(obj)",
      {"Task(t)", "TaskGoal(t, Achieve(ObjectInHand(obj)))", "TaskOutcome(t, Done)", "TaskEnd(t, te)",
       "DesignatorValueAt(d, obj, te)", "DesignatorPropertyAt(d, Color(Green), te)"},
      1.5, kEpisodes * (kGrasps / 3));
}

TEST_F(PermutationTest, PaperQ3UnachievedGoalError) {
  expect_order_free("U(o)",
                    {"TopLevel(tt)", "Task(task)", "Subtask(tt, task)", "TaskGoal(task, o)", "TaskEnd(tt, t)",
                     "not Holds(o, t)"},
                    1.5, kEpisodes);
}

}  // namespace
}  // namespace cramq::datalog
