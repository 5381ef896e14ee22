// `cramq diff` black-box on episodes recorded by `cramq record` (the built binary, CRAMQ_CLI_PATH).
#include <sqlite3.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/cli_runner.h"

namespace {

using cramq::testing::ProcessResult;
using cramq::testing::run_cramq_shell;

using Rows = std::vector<std::vector<std::string>>;

// Every row of `query` on the database at `path`, columns as text ("" for NULL).
Rows sql(const std::string& path, const std::string& query) {
  Rows rows;
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    ADD_FAILURE() << "cannot open " << path;
    sqlite3_close(db);
    return rows;
  }
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db, query.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
    ADD_FAILURE() << sqlite3_errmsg(db) << " in " << query;
  } else {
    while (sqlite3_step(stmt) == SQLITE_ROW) {
      std::vector<std::string>& row = rows.emplace_back();
      for (int c = 0; c < sqlite3_column_count(stmt); ++c) {
        const unsigned char* text = sqlite3_column_text(stmt, c);
        row.emplace_back(text ? reinterpret_cast<const char*>(text) : "");
      }
    }
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return rows;
}

std::set<std::string> column(const Rows& rows) {
  std::set<std::string> out;
  for (const auto& r : rows) out.insert(r.at(0));
  return out;
}

// One logical task (docs/reports.md, "How diff aligns two task trees"), rebuilt from the tasks and
// failures tables without the report library.
struct LogicalTask {
  int attempts = 0;
  long long start = 0, end = 0;
  std::string outcome;
  std::map<std::string, int> failures;  // class -> count, raised by it or under an earlier attempt
};

// Path (`/name[Goal]/name#2`) -> logical task, for every task of the episode named `episode`.
std::map<std::string, LogicalTask> logical_tasks(const std::string& db, const std::string& episode) {
  struct Row {
    long long id, start, end;
    std::string key, outcome;
  };
  std::map<std::string, std::vector<Row>> children;  // parent id ("" at top level) -> in start order
  for (const auto& r : sql(db,
                           "SELECT x.task, COALESCE(x.parent, ''), COALESCE(n.functor, n.text), "
                           "COALESCE(g.text, ''), x.t_start, "
                           "x.t_end, COALESCE(o.text, '') FROM tasks x JOIN episodes e USING (episode) "
                           "JOIN terms n ON n.term = x.name LEFT JOIN terms g ON g.term = x.goal "
                           "LEFT JOIN terms o ON o.term = x.outcome WHERE e.name = '" +
                               episode + "' ORDER BY x.t_start, x.task")) {
    const std::string key = r[2] + (r[3].empty() ? "" : "[" + r[3] + "]");
    children[r[1]].push_back({std::stoll(r[0]), std::stoll(r[4]), std::stoll(r[5]), key, r[6]});
  }
  std::map<long long, std::vector<std::string>> raised;  // task -> failure classes it raised
  for (const auto& r : sql(db,
                           "SELECT f.task, c.text FROM failures f JOIN episodes e USING (episode) "
                           "JOIN terms c ON c.term = f.class WHERE e.name = '" +
                               episode + "'")) {
    raised[std::stoll(r[0])].push_back(r[1]);
  }
  std::function<void(long long, std::map<std::string, int>&)> subtree_failures =
      [&](long long task, std::map<std::string, int>& out) {
        for (const std::string& c : raised[task]) ++out[c];
        for (const Row& child : children[std::to_string(task)]) subtree_failures(child.id, out);
      };
  std::map<std::string, LogicalTask> out;
  std::function<void(const std::string&, const std::string&)> walk = [&](const std::string& parent,
                                                                         const std::string& prefix) {
    const std::vector<Row>& siblings = children[parent];
    std::map<std::string, int> logical_count;  // key -> logical tasks so far
    std::set<std::size_t> taken;
    for (std::size_t i = 0; i < siblings.size(); ++i) {
      if (taken.count(i)) continue;
      // The attempts: this occurrence and the later ones of its key, up to the first that did not fail.
      std::vector<std::size_t> attempts = {i};
      for (std::size_t j = i + 1; j < siblings.size() && siblings[attempts.back()].outcome == "Failed"; ++j) {
        if (siblings[j].key == siblings[i].key) attempts.push_back(j);
      }
      taken.insert(attempts.begin(), attempts.end());
      const int k = ++logical_count[siblings[i].key];
      const std::string path = prefix + "/" + siblings[i].key + (k > 1 ? "#" + std::to_string(k) : "");
      LogicalTask& t = out[path];
      t.attempts = static_cast<int>(attempts.size());
      t.start = siblings[attempts.front()].start;
      t.end = siblings[attempts.back()].end;
      t.outcome = siblings[attempts.back()].outcome;
      for (std::size_t a = 0; a + 1 < attempts.size(); ++a)
        subtree_failures(siblings[attempts[a]].id, t.failures);
      for (const std::string& c : raised[siblings[attempts.back()].id]) ++t.failures[c];
      walk(std::to_string(siblings[attempts.back()].id), path);
    }
  };
  walk("", "");
  return out;
}

std::string attempts_text(int n) {
  return std::to_string(n) + (n == 1 ? " attempt" : " attempts");
}

class DiffRecorded : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("cramq-diff-rec-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string record(const std::string& name, const std::string& args) {
    const std::string path = (dir_ / name).string();
    const ProcessResult r = run_cramq_shell("record " + args + " -o " + path + " 2>&1");
    EXPECT_EQ(r.exit_code, 0) << r.out;
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(DiffRecorded, SameScenarioAndSeedRecordedTwiceHasNoDifferences) {
  const auto a = record("a.cramlog", "--scenario set-table --seed 3");
  const auto b = record("b.cramlog", "--scenario set-table --seed 3");
  const ProcessResult r = run_cramq_shell("diff " + a + " " + b + " 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("no differences"), std::string::npos) << r.out;
}

TEST_F(DiffRecorded, SameObjectTwiceBugIsOneAddedPlaceAndNoChangedOutcomes) {
  const auto clean = record("clean.cramlog", "--scenario set-table --seed 3");
  const auto bug = record("bug.cramlog", "--scenario set-table --seed 3 --bug same-object-twice");
  const ProcessResult r = run_cramq_shell("diff " + clean + " " + bug + " --json");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto& counts = j["counts"];
  EXPECT_EQ(counts["added"], 1) << r.out;
  EXPECT_EQ(counts["missing"], 0) << r.out;
  EXPECT_EQ(counts["outcome"], 0) << r.out;
  EXPECT_EQ(counts["failures"], 0) << r.out;
  const auto& first = j["pairs"][0]["differences"][0];
  EXPECT_EQ(first["category"], "added");
  EXPECT_NE(first["subject"].get<std::string>().find("Achieve(ObjectPlacedAt(Cup1, Counter))"),
            std::string::npos);
  // The extra place leaves Cup1 somewhere else at the end.
  EXPECT_GT(counts["occasions"].get<int>(), 0);
  // Only the categories asked for decide the exit status.
  EXPECT_EQ(run_cramq_shell("diff " + clean + " " + bug + " --fail-on outcome,failures").exit_code, 0);
}

// Issue #7: a seed whose grasp fails once and is retried (the episode still succeeds) against a seed
// with the same scene whose grasp succeeds at once. Only grasps can fail (perception, navigation and
// collisions are off), and both seeds put the cup in the Cupboard, so the trees differ only there. The
// expected differences are computed from the imported database, not from diff's code.
TEST_F(DiffRecorded, RecoveredGraspFailureIsOneFailureAndOneRetryOfTheGraspOnly) {
  const std::string options =
      "--scenario fetch-cup --objects 1 --grasp-failure 0.3 --perception-miss 0 --navigation-failure 0 "
      "--collision 0";
  record("clean.cramlog", options + " --seed 4");
  record("retried.cramlog", options + " --seed 19");
  const std::string db = (dir_ / "episodes.db").string();
  const ProcessResult imported = run_cramq_shell("import -d " + db + " " + (dir_ / "clean.cramlog").string() +
                                                 " " + (dir_ / "retried.cramlog").string() + " 2>&1");
  ASSERT_EQ(imported.exit_code, 0) << imported.out;
  const std::string a = "fetch-cup-4", b = "fetch-cup-19";

  // What makes the pair: the same scene, no failure in A, recovered failures in B, both succeed.
  auto initial_cup = [&](const std::string& e) {
    return column(sql(db,
                      "SELECT t.text FROM occasions o JOIN episodes e USING (episode) JOIN terms t ON "
                      "t.term = o.term WHERE e.name = '" +
                          e + "' AND o.t_begin = 0 AND t.text LIKE 'Loc(Cup1, %'"));
  };
  ASSERT_EQ(initial_cup(a), initial_cup(b));
  ASSERT_EQ(initial_cup(a).size(), 1u);
  const std::map<std::string, LogicalTask> ta = logical_tasks(db, a), tb = logical_tasks(db, b);
  ASSERT_EQ(ta.at("/fetch-cup").outcome, "Done");
  ASSERT_EQ(tb.at("/fetch-cup").outcome, "Done");
  auto failure_classes = [&](const std::string& e) {
    return sql(db,
               "SELECT c.text FROM failures f JOIN episodes e USING (episode) JOIN terms c ON c.term = "
               "f.class WHERE e.name = '" +
                   e + "'");
  };
  ASSERT_TRUE(failure_classes(a).empty());
  ASSERT_FALSE(failure_classes(b).empty());
  for (const auto& r : failure_classes(b)) ASSERT_EQ(r[0], "ManipulationFailed");

  // The expected differences, category by category, as (category, subject, a, b).
  using Entry = std::tuple<std::string, std::string, std::string, std::string>;
  std::multiset<Entry> expected;
  std::map<std::string, std::pair<double, double>> expected_durations;  // subject -> seconds in A, B
  for (const auto& [path, t] : tb) {
    const std::size_t slash = path.rfind('/');
    if (!ta.count(path) && (slash == 0 || ta.count(path.substr(0, slash)))) {
      expected.insert({"added", path, "", ""});
    }
  }
  for (const auto& [path, t] : ta) {
    const std::size_t slash = path.rfind('/');
    if (!tb.count(path)) {
      if (slash == 0 || tb.count(path.substr(0, slash))) expected.insert({"missing", path, "", ""});
      continue;
    }
    const LogicalTask& u = tb.at(path);
    if (t.outcome != u.outcome) expected.insert({"outcome", path, t.outcome, u.outcome});
    std::set<std::string> classes;
    for (const auto& [c, n] : t.failures) classes.insert(c);
    for (const auto& [c, n] : u.failures) classes.insert(c);
    for (const std::string& c : classes) {
      const int na = t.failures.count(c) ? t.failures.at(c) : 0,
                nb = u.failures.count(c) ? u.failures.at(c) : 0;
      if (na != nb) expected.insert({"failures", path, std::to_string(na), std::to_string(nb)});
    }
    if (t.attempts != u.attempts)
      expected.insert({"retries", path, attempts_text(t.attempts), attempts_text(u.attempts)});
    // The documented default threshold: more than 50 % of A's duration and more than 0.5 s.
    const double da = static_cast<double>(t.end - t.start) / 1e9,
                 db_s = static_cast<double>(u.end - u.start) / 1e9;
    if (std::abs(db_s - da) > 0.5 * da && std::abs(db_s - da) > 0.5) {
      expected.insert({"duration", path, "", ""});
      expected_durations[path] = {da, db_s};
    }
  }
  const std::string achieved =
      "SELECT DISTINCT g.text FROM tasks x JOIN episodes e USING (episode) JOIN terms g "
      "ON g.term = x.goal JOIN terms o ON o.term = x.outcome WHERE o.text = 'Done' AND "
      "e.name = ";
  const std::string at_end =
      "SELECT DISTINCT t.text FROM occasions o JOIN episodes e USING (episode) JOIN terms t "
      "ON t.term = o.term WHERE (o.t_end = 9223372036854775807 OR (o.t_begin <= "
      "e.duration_ns AND e.duration_ns < o.t_end)) AND e.name = ";
  for (const std::string& category : {std::string("goals"), std::string("occasions")}) {
    const std::string& q = category == "goals" ? achieved : at_end;
    const auto sa = column(sql(db, q + "'" + a + "'")), sb = column(sql(db, q + "'" + b + "'"));
    ASSERT_FALSE(sa.empty()) << category;
    for (const auto& x : sa)
      if (!sb.count(x)) expected.insert({category, x, "", ""});
    for (const auto& x : sb)
      if (!sa.count(x)) expected.insert({category, x, "", ""});
  }
  // The pair was chosen for this shape: the retried grasp reports its failure and its retry.
  std::size_t failures = 0, retries = 0;
  for (const auto& e : expected) {
    failures += std::get<0>(e) == "failures";
    retries += std::get<0>(e) == "retries";
  }
  ASSERT_EQ(failures, 1u);
  ASSERT_EQ(retries, 1u);

  const ProcessResult r = run_cramq_shell("diff " + a + " " + b + " -d " + db + " --json");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["pairs"].size(), 1u);
  std::multiset<Entry> reported;
  for (const auto& d : j["pairs"][0]["differences"]) {
    const std::string category = d["category"], subject = d["subject"];
    if (category == "duration") {
      // Rendered as seconds with three decimals ("3.413s").
      ASSERT_TRUE(expected_durations.count(subject)) << d.dump();
      EXPECT_NEAR(std::stod(d["a"].get<std::string>()), expected_durations[subject].first, 0.001) << d.dump();
      EXPECT_NEAR(std::stod(d["b"].get<std::string>()), expected_durations[subject].second, 0.001)
          << d.dump();
      reported.insert({category, subject, "", ""});
    } else if (category == "goals" || category == "occasions") {
      reported.insert({category, subject, "", ""});
    } else {
      reported.insert({category, subject, d["a"], d["b"]});
    }
  }
  EXPECT_EQ(reported, expected) << r.out;
  // The failure is reported as new, by class.
  for (const auto& d : j["pairs"][0]["differences"]) {
    if (d["category"] == "failures") {
      EXPECT_EQ(d["detail"], "ManipulationFailed new") << d.dump();
    }
  }
  EXPECT_EQ(j["counts"]["failures"], 1) << r.out;
  EXPECT_EQ(j["counts"]["retries"], 1) << r.out;
  EXPECT_EQ(j["counts"]["outcome"], 0) << r.out;
}

}  // namespace
