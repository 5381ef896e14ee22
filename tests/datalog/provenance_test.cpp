// #19: `cramq query --why`. Explanations of the standard library's answers on episodes recorded with
// `cramq record`, each verified by the independent proof checker (proof_checker.h), and the CLI's
// tree and JSON.
#include <sqlite3.h>

#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/cli_runner.h"
#include "cramq/datalog/engine.h"
#include "cramq/datalog/provenance.h"
#include "cramq/store/database.h"
#include "proof_checker.h"

namespace cramq {
namespace {

namespace fs = std::filesystem;
using datalog::Explanation;
using datalog::ProofNode;

fs::path* g_dir = nullptr;

std::string db_path() {
  return (*g_dir / "episodes.db").string();
}

class Why : public ::testing::Test {
 protected:
  // Three default set-table episodes, one with the same-object-twice bug and a clean-table one.
  static void SetUpTestSuite() {
    g_dir = new fs::path(fs::temp_directory_path() / ("cramq_why_test_" + std::to_string(::getpid())));
    fs::remove_all(*g_dir);
    fs::create_directories(*g_dir / "logs");
    const std::string logs = (*g_dir / "logs").string();
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"record", "--scenario", "set-table", "--seed", "1", "--episodes", "3",
                                   "-o", logs},
          {"record", "--scenario", "set-table", "--seed", "11", "--bug", "same-object-twice", "-o",
           logs + "/bug.cramlog"},
          {"record", "--scenario", "clean-table", "--seed", "2", "-o", logs + "/clean.cramlog"},
          {"import", "-d", db_path(), logs}}) {
      testing::ProcessResult r = testing::run_cramq(args);
      ASSERT_EQ(r.exit_code, 0) << r.describe();
    }
  }
  static void TearDownTestSuite() {
    fs::remove_all(*g_dir);
    delete g_dir;
    g_dir = nullptr;
  }

  void SetUp() override {
    auto database = store::Database::open(db_path(), store::OpenMode::kReadOnly);
    ASSERT_TRUE(database.is_ok()) << database.status().message();
    database_ = std::move(*database);
    auto engine = datalog::QueryEngine::open(*database_, datalog::EngineOptions{});
    ASSERT_TRUE(engine.is_ok()) << engine.status().message();
    engine_ = std::move(*engine);
    // The checker reads the file through a connection of its own, not the engine's.
    ASSERT_EQ(sqlite3_open_v2(db_path().c_str(), &db_, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  }
  void TearDown() override {
    sqlite3_close(db_);
    engine_.reset();
  }

  // The explanations of the first `rows` answers of `program`.
  std::vector<Explanation> why(const std::string& program, datalog::WhyOptions options = {},
                               datalog::QueryResult* out = nullptr, std::size_t rows = 25) {
    auto result = engine_->run(program, "<query>", datalog::RunOptions{});
    EXPECT_TRUE(result.is_ok()) << result.status().message();
    if (!result.is_ok()) return {};
    if (result->rows.size() > rows) result->rows.resize(rows);
    auto explained =
        datalog::explain(*engine_, *database_, program, "<query>", datalog::RunOptions{}, *result, options);
    EXPECT_TRUE(explained.is_ok()) << explained.status().message();
    if (out) *out = *result;
    return explained.is_ok() ? *explained : std::vector<Explanation>{};
  }

  // Every explanation passes the checker; returns the facts it verified.
  int expect_checked(const std::vector<Explanation>& explanations, const std::string& what) {
    int facts = 0;
    for (const Explanation& e : explanations) {
      testing::ProofCheck check = testing::check_proof(db_, e);
      for (const std::string& p : check.problems) ADD_FAILURE() << what << ": " << p;
      EXPECT_GT(check.steps_checked, 0) << what;
      facts += check.facts_checked;
    }
    return facts;
  }

  std::unique_ptr<store::Database> database_;  // outlives the engine, which reads it
  std::unique_ptr<datalog::QueryEngine> engine_;
  sqlite3* db_ = nullptr;
};

const ProofNode* find(const ProofNode& n, ProofNode::Kind kind, const std::string& predicate) {
  if (n.kind == kind && n.predicate == predicate) return &n;
  for (const ProofNode& c : n.children)
    if (const ProofNode* f = find(c, kind, predicate)) return f;
  return nullptr;
}

std::string evidence(const ProofNode& n, const std::string& key) {
  for (const datalog::Evidence& e : n.evidence)
    if (e.key == key) return e.value;
  return {};
}

datalog::WhyOptions cup_on_table() {
  datalog::WhyOptions o;
  o.pattern = "UnachievedGoalError(Achieve(ObjectPlacedAt(Cup1, _)))";
  return o;
}

TEST_F(Why, UnachievedGoalSaysWhenItsOccasionLastHeldAndWhatEndedIt) {
  std::vector<Explanation> ex = why("UnachievedGoalError(o).", cup_on_table());
  ASSERT_EQ(ex.size(), 1u);
  EXPECT_EQ(ex[0].row[1].text, "Achieve(ObjectPlacedAt(Cup1, Table))");
  const ProofNode* rule = find(ex[0].proof, ProofNode::Kind::kRule, "UnachievedGoalError/1");
  ASSERT_NE(rule, nullptr);
  EXPECT_EQ(rule->rule_file.substr(rule->rule_file.size() - 13), "lib/errors.dl");
  const ProofNode* negation = find(ex[0].proof, ProofNode::Kind::kNegation, "Holds/2");
  ASSERT_NE(negation, nullptr);
  // The cup was placed on the Table, then picked up again to go to the Counter.
  EXPECT_NE(evidence(*negation, "last held").find("ObjectPlacedAt(Cup1, Table) ["), std::string::npos);
  EXPECT_NE(evidence(*negation, "ended during").find("set-table/"), std::string::npos);
  EXPECT_NE(evidence(*negation, "began then").find("ObjectInHand(Cup1)"), std::string::npos);
  EXPECT_EQ(evidence(ex[0].proof, "log").substr(evidence(ex[0].proof, "log").size() - 11), "bug.cramlog");
  EXPECT_GT(expect_checked(ex, "UnachievedGoalError"), 5);
}

TEST_F(Why, EveryStandardLibraryAnswerHasACheckedProof) {
  auto preds = engine_->predicates();
  ASSERT_TRUE(preds.is_ok());
  int predicates = 0, answers = 0, unchecked = 0;
  for (const datalog::PredicateInfo& p : *preds) {
    if (p.builtin || p.file.find("lib/") == std::string::npos) continue;
    datalog::QueryResult result;
    datalog::WhyOptions options;
    // The first rows of each are enough, and keep the suite fast.
    std::vector<Explanation> ex = why(p.name + ".", options, &result, 12);
    ++predicates;
    answers += static_cast<int>(ex.size());
    for (const Explanation& e : ex) {
      testing::ProofCheck check = testing::check_proof(db_, e);
      for (const std::string& problem : check.problems) ADD_FAILURE() << p.name << ": " << problem;
      unchecked += static_cast<int>(check.unchecked.size());
      for (const ProofNode& c : e.proof.children)
        EXPECT_TRUE(c.evidence.empty() || c.evidence[0].key != "no witness") << p.name << ": " << c.literal;
    }
  }
  EXPECT_GE(predicates, 20);
  EXPECT_GT(answers, 100);
  EXPECT_EQ(unchecked, 0);
}

TEST_F(Why, RecursiveProofsAreWellFoundedAndDepthBounded) {
  const std::string program =
      "Above(a, b) :- Subtask(a, b).\n"
      "Above(a, c) :- Above(a, b), Above(b, c).\n"
      "?- Above(a, b), TaskName(b, n), TaskOutcome(b, Failed), TopLevel(a).\n";
  std::vector<Explanation> ex = why(program, {}, nullptr, 3);
  ASSERT_FALSE(ex.empty());
  expect_checked(ex, "Above");  // the checker rejects an atom proven from itself
  datalog::WhyOptions shallow;
  shallow.depth = 1;
  std::vector<Explanation> cut = why(program, shallow, nullptr, 3);
  ASSERT_EQ(cut.size(), ex.size());
  bool cut_somewhere = false;
  for (const Explanation& e : cut)
    cut_somewhere |= find(e.proof, ProofNode::Kind::kNotExpanded, "Above/2") != nullptr;
  EXPECT_TRUE(cut_somewhere);
}

TEST_F(Why, ACycleInTheFactsGivesNoCircularProof) {
  // Path(A, C) has the witness Path(A, A), Path(A, C) too: proving it from itself is skipped.
  const std::string program =
      "Edge(A, B). Edge(B, A). Edge(B, C).\n"
      "Path(x, y) :- Edge(x, y).\n"
      "Path(x, z) :- Path(x, y), Path(y, z).\n"
      "?- Path(x, y).\n";
  std::vector<Explanation> ex = why(program);
  ASSERT_EQ(ex.size(), 6u);
  expect_checked(ex, "Path");
  for (const Explanation& e : ex) EXPECT_FALSE(e.proof.children.empty()) << e.proof.literal;
}

TEST_F(Why, AggregatesListTheirGroupsRows) {
  std::vector<Explanation> counts =
      why("Count(o, count(t)) :- TaskOutcome(t, o). ?- Count(o, n), o = Failed.");
  ASSERT_FALSE(counts.empty());
  const ProofNode* agg = find(counts[0].proof, ProofNode::Kind::kAggregate, "Count/2");
  ASSERT_NE(agg, nullptr);
  EXPECT_FALSE(agg->children.empty());
  EXPECT_LE(agg->children.size(), datalog::WhyOptions{}.group_rows);
  expect_checked(counts, "Count");
}

TEST_F(Why, TheCheckerRejectsATamperedProof) {
  std::vector<Explanation> ex = why("UnachievedGoalError(o).", cup_on_table());
  ASSERT_EQ(ex.size(), 1u);
  ASSERT_TRUE(testing::check_proof(db_, ex[0]).problems.empty());
  // A stored fact with another time: not in the database.
  Explanation wrong_time = ex[0];
  ProofNode* end = const_cast<ProofNode*>(find(wrong_time.proof, ProofNode::Kind::kStored, "TaskEnd/2"));
  ASSERT_NE(end, nullptr);
  end->args[1].id += 1;
  EXPECT_FALSE(testing::check_proof(db_, wrong_time).problems.empty());
  // A negation of an occasion that held at the time.
  Explanation held = ex[0];
  ProofNode* neg = const_cast<ProofNode*>(find(held.proof, ProofNode::Kind::kNegation, "Holds/2"));
  ASSERT_NE(neg, nullptr);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(
      sqlite3_prepare_v2(db_,
                         "SELECT o.t_begin FROM occasions o JOIN terms t ON t.term = o.term WHERE t.text = "
                         "'ObjectPlacedAt(Cup1, Table)' AND o.episode = ?1",
                         -1, &st, nullptr),
      SQLITE_OK);
  sqlite3_bind_int64(st, 1, neg->episode);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  neg->args[1].id = sqlite3_column_int64(st, 0);  // when the cup had just been placed on the Table
  sqlite3_finalize(st);
  EXPECT_FALSE(testing::check_proof(db_, held).problems.empty());
  Explanation step = ex[0];
  ProofNode* rule = const_cast<ProofNode*>(find(step.proof, ProofNode::Kind::kRule, "UnachievedGoalError/1"));
  ASSERT_NE(rule, nullptr);
  rule->children.pop_back();  // a step that leaves out a body literal is not an instance of the rule
  EXPECT_FALSE(testing::check_proof(db_, step).problems.empty());
}

TEST(WhyPattern, MatchesAnswersByShape) {
  std::vector<datalog::Value> row(2);
  row[0].kind = datalog::ValueKind::kEpisode;
  row[1].kind = datalog::ValueKind::kTerm;
  row[1].text = "Achieve(ObjectPlacedAt(Cup1, Table))";
  EXPECT_TRUE(*datalog::matches_pattern("U(Achieve(ObjectPlacedAt(Cup1, _)))", row));
  EXPECT_TRUE(*datalog::matches_pattern("U(o)", row));
  EXPECT_FALSE(*datalog::matches_pattern("U(Achieve(ObjectPlacedAt(Bowl1, _)))", row));
  EXPECT_FALSE(*datalog::matches_pattern("U(Achieve(_, _))", row));
  EXPECT_FALSE(datalog::matches_pattern("U(a, b)", row).is_ok());
  EXPECT_FALSE(datalog::matches_pattern("not an atom(", row).is_ok());
}

TEST_F(Why, CliPrintsATreeAndStableJson) {
  const std::vector<std::string> base = {"query", db_path(), "-e", "UnachievedGoalError(o)."};
  std::vector<std::string> tree = base;
  tree.insert(tree.end(), {"--why", "U(Achieve(ObjectPlacedAt(Cup1, _)))"});
  testing::ProcessResult r = testing::run_cramq(tree);
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_NE(r.out.find("answer 1: set-table-11-same-object-twice"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("    UnachievedGoalError(Achieve(ObjectPlacedAt(Cup1, Table)))  by lib/errors.dl:"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("last held: ObjectPlacedAt(Cup1, Table) ["), std::string::npos) << r.out;
  std::vector<std::string> json = tree;
  json.insert(json.end(), {"--format", "json"});
  testing::ProcessResult a = testing::run_cramq(json);
  testing::ProcessResult b = testing::run_cramq(json);
  ASSERT_EQ(a.exit_code, 0) << a.describe();
  EXPECT_EQ(a.out, b.out);
  nlohmann::json doc = nlohmann::json::parse(a.out);
  ASSERT_EQ(doc["answers"].size(), 1u);
  EXPECT_EQ(doc["answers"][0]["proof"]["children"][0]["kind"], "rule");
  // Only the answers matching the pattern are explained.
  std::vector<std::string> none = base;
  none.insert(none.end(), {"--why", "U(Achieve(ObjectInHand(_)))", "--format", "json"});
  r = testing::run_cramq(none);
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_TRUE(nlohmann::json::parse(r.out)["answers"].empty());
  std::vector<std::string> all = base;
  all.push_back("--why");
  r = testing::run_cramq(all);
  EXPECT_NE(r.out.find("answer 2: "), std::string::npos) << r.out;
  std::vector<std::string> csv = tree;
  csv.insert(csv.end(), {"--format", "csv"});
  EXPECT_EQ(testing::run_cramq(csv).exit_code, 2);
  std::vector<std::string> bad = base;
  bad.insert(bad.end(), {"--why", "U(("});
  r = testing::run_cramq(bad);
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_NE(r.err.find("--why"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace cramq
