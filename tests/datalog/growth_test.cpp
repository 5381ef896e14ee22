// #13 item 5 ("cost linear in the corpus"): every standard-library predicate and every example of
// docs/query-language.md, run on two corpora of bench/corpus episodes (objects of their own in every
// episode, deep task trees), N and 4N episodes of the same size. The work a query does (SQLite VM
// steps) may grow with the corpus, not faster: more than 4.5x for 4x the episodes fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "common/temp_dir.h"
#include "corpus.h"
#include "cramq/datalog/engine.h"
#include "cramq/store/database.h"
#include "cramq/store/importer.h"
#include "docs_examples.h"
#include "kitchen_db.h"

namespace cramq::datalog::testing {
namespace {

constexpr int kEpisodes = 4;  // N
constexpr int kTasksPerEpisode = 800;
constexpr double kMaxGrowth = 4.5;  // for 4x the episodes

// Rules and examples whose work grows faster than the corpus today, each with the growth measured
// when it was listed (VM steps, N to 4N episodes). The test checks that they still grow faster, so
// that the list must shrink when the planner fixes them. Empty: every stdlib rule and docs example
// grows with the corpus.
const std::set<std::string> kKnownSuperlinear = {};
// Examples whose answers themselves grow faster than the corpus (a cross product with every
// episode): their work may grow as their answers do, up to 1.1x that.
const std::set<std::string> kOutputBound = {
    "% In how many episodes does a goal fail?",
    // Pairs of equated designators: the corpora's later episodes equate more of them (2 answers on N
    // episodes, 18 on 4N).
    "?- DesignatorEqual(d1, d2), DesignatorValueAt(d1, obj, 16s), DesignatorPropertyAt(d1, Color(c), 16s).",
    // Every failure with every other episode running then: the corpora's episodes overlap in time.
    "% When, on the wall clock, did each failure happen, and what was another episode doing then?",
};

class GrowthTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new cramq::testing::TempDir("cramq-growth");
    small_ = build(kEpisodes, "small");
    large_ = build(4 * kEpisodes, "large");
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }

  // Writes `episodes` episodes (numbers 0..episodes-1) and imports them as `cramq import` does.
  static std::string build(int episodes, const std::string& name) {
    cramq::bench::CorpusOptions options;
    options.seed = 13;
    options.episodes = episodes;
    options.min_tasks = kTasksPerEpisode;
    auto shapes = cramq::bench::write_corpus(options, dir_->file(name));
    EXPECT_TRUE(shapes.is_ok()) << shapes.status().to_string();
    const std::string db_path = dir_->file(name + ".db");
    auto db = store::Database::open(db_path, store::OpenMode::kCreate);
    EXPECT_TRUE(db.is_ok()) << db.status().to_string();
    if (!shapes.is_ok() || !db.is_ok()) return db_path;
    for (const auto& shape : *shapes) {
      EXPECT_GE(shape.max_depth, 10) << shape.name;
      auto imported = store::import_log(**db, shape.path);
      EXPECT_TRUE(imported.is_ok()) << imported.status().to_string();
    }
    const Status stats = (*db)->update_planner_statistics();
    EXPECT_TRUE(stats.ok()) << stats.to_string();
    return db_path;
  }

  static std::unique_ptr<QueryEngine> engine(const std::string& path) {
    EngineOptions options;
    // A runaway query fails the test instead of hanging it; wall-clock, so it leaves room for a loaded
    // machine (the slowest examples are cross products with every episode).
    options.timeout_seconds = 240;
    auto opened = open_engine_at(path, options);
    EXPECT_TRUE(opened.is_ok()) << opened.status().to_string();
    return opened.is_ok() ? std::move(*opened) : nullptr;
  }

  static cramq::testing::TempDir* dir_;
  static std::string small_, large_;
};

cramq::testing::TempDir* GrowthTest::dir_ = nullptr;
std::string GrowthTest::small_, GrowthTest::large_;

struct Query {
  std::string name;   // a predicate, or the first line of a docs example
  std::string where;  // for messages: the predicate, or docs/query-language.md:<line>
  std::string program;
  RunOptions options;
};

std::vector<Query> queries(QueryEngine& engine) {
  std::vector<Query> all;
  auto predicates = engine.predicates();
  EXPECT_TRUE(predicates.is_ok());
  if (predicates.is_ok()) {
    for (const auto& p : *predicates) {
      if (p.builtin || p.file.find("/lib/") == std::string::npos) continue;
      Query q{p.name, p.name, "", {}};
      q.options.predicate = p.name;
      all.push_back(q);
    }
  }
  for (const auto& [line, program] : docs_datalog_examples()) {
    all.push_back({program.substr(0, program.find('\n')),
                   "docs/query-language.md:" + std::to_string(line),
                   program,
                   {}});
  }
  return all;
}

TEST_F(GrowthTest, NoStdlibRuleOrDocsExampleGrowsFasterThanTheCorpus) {
  auto small = engine(small_), large = engine(large_);
  ASSERT_NE(small, nullptr);
  ASSERT_NE(large, nullptr);
  const std::vector<Query> all = queries(*small);
  ASSERT_GE(all.size(), 30u);  // the library's rules and the docs' examples were found
  std::vector<std::string> report;
  for (const Query& q : all) {
    auto a = small->run(q.program, q.name, q.options);
    auto b = large->run(q.program, q.name, q.options);
    ASSERT_TRUE(a.is_ok()) << q.where << ": " << a.status().to_string();
    ASSERT_TRUE(b.is_ok()) << q.where << ": " << b.status().to_string();
    // +1: a query that does no work (or has no answers) on either corpus has growth 1.
    const double growth = static_cast<double>(b->vm_steps + 1) / static_cast<double>(a->vm_steps + 1);
    const double answers = static_cast<double>(b->rows.size() + 1) / static_cast<double>(a->rows.size() + 1);
    report.push_back(q.where + ": steps " + std::to_string(a->vm_steps) + " -> " +
                     std::to_string(b->vm_steps) + " (" + std::to_string(growth) + "x), answers " +
                     std::to_string(a->rows.size()) + " -> " + std::to_string(b->rows.size()));
    if (kKnownSuperlinear.count(q.name) != 0) {
      EXPECT_GT(growth, kMaxGrowth) << q.where << " no longer grows faster than the corpus (" << growth
                                    << "x): remove it from kKnownSuperlinear";
    } else if (kOutputBound.count(q.name) != 0) {
      EXPECT_GT(answers, kMaxGrowth) << q.where << ": its answers no longer grow faster than the corpus";
      EXPECT_LE(growth, 1.1 * answers)
          << q.where << ": VM steps grow " << growth << "x, answers " << answers << "x";
    } else {
      EXPECT_LE(growth, kMaxGrowth) << q.where << ": VM steps " << a->vm_steps << " on " << kEpisodes
                                    << " episodes, " << b->vm_steps << " on " << 4 * kEpisodes;
    }
  }
  for (const std::string& line : report) std::printf("%s\n", line.c_str());
}

// The paper's Q1 in its literal order on deep trees with objects of their own: a grasp task has many
// times the mean descendants of a task, so the plan must start from the navigation goals and look up
// each one's ancestors (goal_closure_shapes), as the race's hand-written SQL does, not from the grasp
// goals and list their subtrees.
TEST_F(GrowthTest, ThePapersQ1InItsWrittenOrderStartsFromTheNavigationGoals) {
  auto large = engine(large_);
  ASSERT_NE(large, nullptr);
  auto plan = large->explain(
      "Q1(task, obj) :- Task(task), TaskGoal(task, Achieve(Loc(Robot, loc))), Task(super), "
      "Subtask+(super, task), TaskGoal(super, Achieve(ObjectInHand(obj))). ?- Q1(task, obj).",
      "<q1>", {});
  ASSERT_TRUE(plan.is_ok()) << plan.status().to_string();
  const std::size_t rule = plan->find("Q1(task, obj) :- ");
  ASSERT_NE(rule, std::string::npos) << *plan;
  const std::size_t header = plan->find("literal", rule);
  ASSERT_NE(header, std::string::npos) << *plan;
  const std::size_t first = plan->find('\n', header) + 1;
  const std::string navigation = "  2  TaskGoal(task, Achieve(Loc(Robot, loc)))";
  EXPECT_EQ(plan->compare(first, navigation.size(), navigation), 0) << *plan;
}

}  // namespace
}  // namespace cramq::datalog::testing
