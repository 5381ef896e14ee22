// `cramq query` on PostgreSQL answers what it answers on SQLite (#18 item 3): the committed sample logs
// imported into both, then the paper's four queries, every ```datalog example of
// docs/query-language.md (docs_examples.h) and every predicate of the standard library (lib/*.dl)
// answered by the engine on both databases, row by row; and the CLI on a postgresql:// URL.
#include <gtest/gtest.h>

#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "common/cli_runner.h"
#include "cramq/datalog/engine.h"
#include "cramq/store/database.h"
#include "cramq/store/pose_samples.h"
#include "datalog/docs_examples.h"
#include "pg_test_util.h"

namespace cramq::testing::pg {
namespace {

namespace fs = std::filesystem;
using datalog::QueryEngine;

constexpr const char* kPaperQueries[] = {
    "NavigatedToGrasp(nav, obj) :- TaskGoal(nav, Achieve(Loc(Robot, loc))), Subtask+(grasp, nav), "
    "TaskGoal(grasp, Achieve(ObjectInHand(obj))). NavigatedToGrasp.",
    "GraspedGreen(obj) :- Task(t), TaskGoal(t, Achieve(ObjectInHand(obj))), TaskOutcome(t, Done), "
    "TaskEnd(t, te), DesignatorValueAt(d, obj, te), DesignatorPropertyAt(d, Color(Green), te). GraspedGreen.",
    "UnachievedGoalError(o) :- TopLevel(tt), Task(task), Subtask(tt, task), TaskGoal(task, o), "
    "TaskEnd(tt, t), not Holds(o, t). UnachievedGoalError.",
    "RobotAtFailure(task, cls, p) :- TaskFailureDescription(task, e), FailureClass(e, cls), "
    "TaskEnd(task, t), Holds(Loc(Robot, p), t). RobotAtFailure.",
};

// The sample logs in an SQLite file and in a PostgreSQL database, imported once for the suite.
class PostgresQueryTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Each test runs in a process of its own (gtest_discover_tests), two at once under ctest -j2: the
    // databases are the process's.
    const std::string suffix = std::to_string(::getpid());
    sqlite_path_ =
        new std::string(std::string(CRAMQ_BINARY_DIR) + "/test-dbs/pg_query_samples_" + suffix + ".db");
    fs::create_directories(fs::path(*sqlite_path_).parent_path());
    fs::remove(*sqlite_path_);
    const std::string logs = std::string(CRAMQ_SOURCE_DIR) + "/sample_logs";
    ProcessResult a = run_cramq({"import", logs, "-d", *sqlite_path_});
    ASSERT_EQ(a.exit_code, 0) << a.err;
    url_ = new std::string(fresh_database("cramq_query_samples_" + suffix));
    ProcessResult b = run_cramq({"import", logs, "-d", *url_});
    ASSERT_EQ(b.exit_code, 0) << b.err;
  }
  static void TearDownTestSuite() {
    if (sqlite_path_) fs::remove(*sqlite_path_);
    delete sqlite_path_;
    delete url_;
    sqlite_path_ = url_ = nullptr;
  }

  static std::unique_ptr<QueryEngine> engine(const std::string& where) {
    auto db = store::Database::open(where, store::OpenMode::kReadOnly);
    EXPECT_TRUE(db.is_ok()) << db.status().message();
    if (!db) return nullptr;
    auto e = QueryEngine::open(std::move(*db), datalog::EngineOptions{});
    EXPECT_TRUE(e.is_ok()) << e.status().message();
    return e ? std::move(*e) : nullptr;
  }
  // Each row as "v1 | v2 | ...", or the error.
  static std::vector<std::string> rows(QueryEngine& e, const std::string& program,
                                       const datalog::RunOptions& o, std::string* error) {
    auto result = e.run(program, "<test>", o);
    std::vector<std::string> out;
    if (!result) {
      *error = result.status().message();
      return out;
    }
    for (const auto& row : result->rows) {
      std::string line;
      for (const datalog::Value& v : row) line += (line.empty() ? "" : " | ") + v.text;
      out.push_back(line);
    }
    return out;
  }

  // "id|uuid|log_id" rows -> `Desig#id` -> `Desig(uuid:log_id)`.
  static std::map<std::string, std::string> designator_names(const std::vector<std::string>& rows) {
    std::map<std::string, std::string> out;
    for (const std::string& r : rows) {
      const std::size_t a = r.find('|');
      out["Desig#" + r.substr(0, a)] = "Desig(" + r.substr(a + 1) + ")";
    }
    return out;
  }
  // `text` with each Desig#N replaced by names[Desig#N] (its episode and log id).
  static std::string renamed(const std::string& text, const std::map<std::string, std::string>& names) {
    static const std::regex kDesignator("Desig#[0-9]+");
    std::string out;
    auto last = text.cbegin();
    for (std::sregex_iterator it(text.begin(), text.end(), kDesignator), end; it != end; ++it) {
      out.append(last, (*it)[0].first);
      auto found = names.find(it->str());
      out += found == names.end() ? it->str() : found->second;
      last = (*it)[0].second;
    }
    out.append(last, text.cend());
    return out;
  }
  // `text` with every designator (Desig#N or Desig(uuid|log id)) written `Desig`.
  static std::string any_designator(const std::string& text) {
    static const std::regex kDesignator("Desig(#[0-9]+|\\([^)]*\\))");
    return std::regex_replace(text, kDesignator, "Desig");
  }
  static std::vector<std::string> named(std::vector<std::string> rows,
                                        const std::map<std::string, std::string>& names) {
    for (std::string& row : rows) row = renamed(row, names);
    std::sort(rows.begin(), rows.end());
    return rows;
  }
  // Each backend's designator ids (its own allocation) by episode UUID and log id.
  static std::map<std::string, std::string> designators(const std::string& where) {
    const std::string by_log_id =
        "SELECT d.designator, e.uuid, d.log_id FROM designators AS d JOIN episodes AS e ON e.episode = "
        "d.episode";
    if (where == *url_) {
      PGconn* conn = connect(where);
      auto names = designator_names(pg::rows(conn, by_log_id));
      PQfinish(conn);
      return names;
    }
    sqlite3* file = nullptr;
    EXPECT_EQ(sqlite3_open_v2(where.c_str(), &file, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    EXPECT_TRUE(store::attach_pose_samples(file));
    auto names = designator_names(pg::rows(file, by_log_id));
    sqlite3_close(file);
    return names;
  }

  static std::string* sqlite_path_;
  static std::string* url_;
};

std::string* PostgresQueryTest::sqlite_path_ = nullptr;
std::string* PostgresQueryTest::url_ = nullptr;

TEST_F(PostgresQueryTest, TheAnswerSuiteAnswersTheSameAsOnSqlite) {
  auto lite = engine(*sqlite_path_);
  auto pg = engine(*url_);
  ASSERT_NE(lite, nullptr);
  ASSERT_NE(pg, nullptr);
  struct Case {
    std::string name;
    std::string program;
    datalog::RunOptions options;
  };
  // Designator ids are the importer's (each backend allocates its own): answers name a designator by
  // its episode's UUID and its id in the log instead.
  const auto lite_designators = designators(*sqlite_path_);
  const auto pg_designators = designators(*url_);
  ASSERT_FALSE(lite_designators.empty());
  ASSERT_EQ(lite_designators.size(), pg_designators.size());
  std::vector<Case> cases;
  for (const char* q : kPaperQueries) cases.push_back({q, q, {}});
  for (const auto& [line, text] : datalog::testing::docs_datalog_examples())
    cases.push_back({"docs/query-language.md:" + std::to_string(line), text, {}});
  // Every predicate of the standard library, printed whole.
  auto predicates = lite->predicates();
  ASSERT_TRUE(predicates.is_ok()) << predicates.status().message();
  for (const datalog::PredicateInfo& p : *predicates) {
    if (p.builtin || p.file.find("/lib/") == std::string::npos) continue;
    datalog::RunOptions o;
    o.predicate = p.name;
    cases.push_back({p.file + ": " + p.name, "", o});
  }
  int compared = 0, answered = 0, rows_compared = 0;
  for (const Case& c : cases) {
    std::string lite_error, pg_error;
    std::vector<std::string> expected =
        named(rows(*lite, c.program, c.options, &lite_error), lite_designators);
    std::vector<std::string> actual = named(rows(*pg, c.program, c.options, &pg_error), pg_designators);
    if (!lite_error.empty()) {
      // A program SQLite cannot run (a documentation example that shows an error) fails on
      // PostgreSQL too.
      EXPECT_FALSE(pg_error.empty()) << c.name << "\n" << c.program;
      continue;
    }
    ASSERT_EQ(pg_error, "") << c.name << "\n" << c.program;
    EXPECT_EQ(actual, expected) << c.name << "\n" << c.program;
    ++compared;
    if (!expected.empty()) ++answered;
    rows_compared += static_cast<int>(expected.size());
  }
  std::cout << compared << " programs compared (" << answered << " with answers), " << rows_compared
            << " rows\n";
  EXPECT_GT(compared, 30);
  EXPECT_GT(answered, 10);
}

// #20 item 5: wall-clock arithmetic on the episodes row is plain integer SQL on both backends; the
// sample logs start at 2026-01-01T00:00:01Z (set-table-1, clean-table-1, the bug), :02Z (set-table-2)
// and :04Z (set-table-4).
TEST_F(PostgresQueryTest, WallClockAndRunningAtAnswerOnPostgres) {
  auto lite = engine(*sqlite_path_);
  auto pg = engine(*url_);
  ASSERT_NE(lite, nullptr);
  ASSERT_NE(pg, nullptr);
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"?- EpisodeName(e, \"set-table-2\"), WallClock@e(30s, w).",
       {"- | set-table-2 | 2026-01-01T00:00:32Z"}},
      {"?- EpisodeName(e, \"set-table-2\"), WallClock@e(t, 2026-01-01T01:00:32.25+01:00).",
       {"- | set-table-2 | 30.250s"}},
      {"?- EpisodeName(e, \"set-table-4\"), EpisodeStart(e, w), EpisodeEnd(e, u), d = u - w, "
       "WallClock@e(d, u), v = w + 1s.",
       {}},
      {"?- RunningAt(2026-01-01T00:00:03Z), TopLevel(t), TaskStart(t, s), WallClock(s, w), w >= "
       "2026-01-01T00:00:02Z.",
       {"set-table-2 | set-table | 0.000s | 2026-01-01T00:00:02Z"}},
  };
  for (const auto& [program, expected] : cases) {
    std::string lite_error, pg_error;
    std::vector<std::string> lite_rows = rows(*lite, program, {}, &lite_error);
    std::vector<std::string> pg_rows = rows(*pg, program, {}, &pg_error);
    EXPECT_EQ(lite_error, "") << program;
    EXPECT_EQ(pg_error, "") << program;
    EXPECT_EQ(pg_rows, lite_rows) << program;
    // An empty expectation: the same rows as SQLite's, at least one.
    if (expected.empty())
      EXPECT_EQ(lite_rows.size(), 1u) << program;
    else
      EXPECT_EQ(lite_rows, expected) << program;
  }
  std::string error;
  std::vector<std::string> running = rows(*pg, "?- RunningAt(2026-01-01T00:00:03Z).", {}, &error);
  EXPECT_EQ(error, "");
  EXPECT_EQ(running, rows(*lite, "?- RunningAt(2026-01-01T00:00:03Z).", {}, &error));
  EXPECT_EQ(running.size(), 4u);  // all but set-table-4
  for (const std::string& r : running) EXPECT_EQ(r.find("set-table-4"), std::string::npos) << r;
}

TEST_F(PostgresQueryTest, CliAnswersTheSameRowsAsOnTheSqliteFile) {
  for (const char* q : kPaperQueries) {
    ProcessResult lite = run_cramq({"query", "-d", *sqlite_path_, "-e", q});
    ProcessResult pg = run_cramq({"query", "-d", *url_, "-e", q});
    ASSERT_EQ(lite.exit_code, 0) << lite.err;
    EXPECT_EQ(pg.exit_code, 0) << pg.err;
    EXPECT_EQ(pg.out, lite.out) << q;
    EXPECT_NE(pg.out.find(" rows)\n"), std::string::npos) << pg.out;
  }
}

TEST_F(PostgresQueryTest, TheUrlWorksAsTheInputArgumentToo) {
  ProcessResult lite = run_cramq({"query", *sqlite_path_, "-e", kPaperQueries[2]});
  ProcessResult pg = run_cramq({"query", *url_, "-e", kPaperQueries[2]});
  ASSERT_EQ(lite.exit_code, 0) << lite.err;
  EXPECT_EQ(pg.exit_code, 0) << pg.err;
  EXPECT_EQ(pg.out, lite.out);
}

TEST_F(PostgresQueryTest, SqlShowsPostgresParameters) {
  ProcessResult r = run_cramq({"query", "-d", *url_, "--sql", "-e", kPaperQueries[0]});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("= $1"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("?1"), std::string::npos) << r.out;
  // A program the iteration driver runs: its temp tables are PostgreSQL's, typed.
  ProcessResult m = run_cramq({"query", "-d", *url_, "--sql", "-e",
                               "Succ(A, B). Succ(B, C). Even(A). Even(y) :- Odd(x), Succ(x, y). "
                               "Odd(y) :- Even(x), Succ(x, y). ?- Odd(x)."});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_NE(m.out.find("CREATE TEMP TABLE pg_temp."), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("ep bigint"), std::string::npos) << m.out;
}

TEST_F(PostgresQueryTest, MutualRecursionRunsInTheIterationDriver) {
  const std::string program =
      "Succ(A, B). Succ(B, C). Succ(C, D). Even(A). Even(y) :- Odd(x), Succ(x, y). "
      "Odd(y) :- Even(x), Succ(x, y). ?- Odd(x).";
  ProcessResult lite = run_cramq({"query", "-d", *sqlite_path_, "-e", program});
  ProcessResult pg = run_cramq({"query", "-d", *url_, "-e", program});
  ASSERT_EQ(lite.exit_code, 0) << lite.err;
  EXPECT_EQ(pg.exit_code, 0) << pg.err;
  EXPECT_EQ(pg.out, lite.out);
  EXPECT_NE(pg.out.find("D"), std::string::npos) << pg.out;
}

TEST_F(PostgresQueryTest, ExplainPrintsPostgresPlan) {
  ProcessResult r = run_cramq({"query", "-d", *url_, "--explain", "-e", kPaperQueries[2]});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("cost="), std::string::npos) << r.out;
}

// The import copies the planner's numbers from pg_stats into index_statistics, and the engine plans
// with them: --explain's estimates follow the rows, and without the table fall back to defaults.
TEST_F(PostgresQueryTest, ThePlannerReadsTheIndexStatisticsTheImportWrote) {
  PGconn* conn = connect(*url_);
  EXPECT_NE(
      scalar(
          conn,
          "SELECT count(*) FROM index_statistics WHERE idx = 'tasks_by_parent' AND n_distinct IS NOT NULL"),
      "0");
  const std::string q = "?- TopLevel(tt), TaskEnd(tt, t).";
  ProcessResult with = run_cramq({"query", "-d", *url_, "--explain", "-e", q});
  ASSERT_EQ(with.exit_code, 0) << with.err;
  // Five episodes, five top-level tasks: estimated as there are.
  EXPECT_TRUE(std::regex_search(with.out, std::regex("TopLevel\\(tt\\) +5 +5\n"))) << with.out;
  PQclear(PQexec(conn, "DROP TABLE index_statistics"));
  PQfinish(conn);
  ProcessResult without = run_cramq({"query", "-d", *url_, "--explain", "-e", q});
  ASSERT_EQ(without.exit_code, 0) << without.err;
  EXPECT_NE(without.out, with.out);
}

TEST_F(PostgresQueryTest, AProgramPostgresRefusesIsOneLineExitThree) {
  // SQLite turns an integer overflow into a float; PostgreSQL refuses it.
  ProcessResult r = run_cramq({"query", "-d", *url_, "-e", "?- x = 9223372036854775807 * 2."});
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_EQ(r.err, "cramq query: PostgreSQL: bigint out of range\n");
}

TEST_F(PostgresQueryTest, TimeoutCancelsTheServerStatement) {
  ProcessResult r =
      run_cramq({"query", "-d", *url_, "--timeout", "0.5", "-e", "N(0). N(x) :- N(y), x = y + 1. ?- N(x)."});
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("timed out after 0.5 s"), std::string::npos) << r.err;
}

TEST_F(PostgresQueryTest, TheQuerySessionIsReadOnly) {
  auto db = store::Database::open(*url_, store::OpenMode::kReadOnly);
  ASSERT_TRUE(db.is_ok()) << db.status().message();
  Status s = (*db)->exec("INSERT INTO cramq_schema_version VALUES (99)");
  EXPECT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("read-only transaction"), std::string::npos) << s.message();
}

// The standard library's *Error rules, per episode: the same findings, the same report.
TEST_F(PostgresQueryTest, CheckReportsWhatItReportsOnTheSqliteFile) {
  ProcessResult lite = run_cramq({"check", *sqlite_path_, "--format", "json"});
  ProcessResult pg = run_cramq({"check", *url_, "--format", "json"});
  EXPECT_EQ(pg.exit_code, lite.exit_code) << pg.err;
  EXPECT_EQ(lite.exit_code, 1) << lite.err;  // the sample logs hold findings
  // The reports name their source (the path, the URL) and end with their run times.
  auto normalized = [](std::string s, const std::string& source) {
    for (std::size_t at; (at = s.find(source)) != std::string::npos;) s.replace(at, source.size(), "SOURCE");
    return s.substr(0, s.find("\"timing\""));
  };
  EXPECT_EQ(normalized(pg.out, *url_), normalized(lite.out, *sqlite_path_));
  EXPECT_NE(lite.out.find("Error"), std::string::npos) << lite.out;
  // With every finding explained (#19): the same proofs and evidence.
  ProcessResult lite_why = run_cramq({"check", *sqlite_path_, "--why", "--format", "json"});
  ProcessResult pg_why = run_cramq({"check", *url_, "--why", "--format", "json"});
  EXPECT_EQ(pg_why.exit_code, lite_why.exit_code) << pg_why.err;
  EXPECT_EQ(any_designator(normalized(pg_why.out, *url_)),
            any_designator(normalized(lite_why.out, *sqlite_path_)));
  EXPECT_NE(lite_why.out.find("not Holds"), std::string::npos) << lite_why.out;
}

// The readers outside the query engine (diff, timeline, stats, export, check --html, repl) give on
// the PostgreSQL database what they give on the SQLite file of the same logs, byte for byte once the
// database's own name is replaced.
class PostgresReadersTest : public PostgresQueryTest {
 protected:
  void SetUp() override {
    dir_ = fs::path(CRAMQ_BINARY_DIR) / "test-tmp" /
           ("pg-readers-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  static std::string read(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  // `text` with each occurrence of `source` replaced by SOURCE.
  static std::string unnamed(std::string text, const std::string& source) {
    for (std::size_t at; (at = text.find(source)) != std::string::npos;)
      text.replace(at, source.size(), "SOURCE");
    return text;
  }
  // Runs `args` with DB replaced by each database in turn; both must exit as `expected_exit`; returns
  // both standard outputs with the database's name replaced and designators named by episode and log
  // id.
  static std::pair<std::string, std::string> both(const std::vector<std::string>& args, int expected_exit = 0,
                                                  const ProcessOptions& options = {}) {
    std::pair<std::string, std::string> out;
    for (int side = 0; side < 2; ++side) {
      const std::string& db = side == 0 ? *sqlite_path_ : *url_;
      std::vector<std::string> concrete;
      for (const std::string& a : args) concrete.push_back(a == "DB" ? db : a);
      ProcessResult r = run_cramq(concrete, options);
      EXPECT_EQ(r.exit_code, expected_exit) << concrete[0] << " on " << db << ": " << r.err;
      (side == 0 ? out.first : out.second) = renamed(unnamed(r.out, db), designators(db));
    }
    return out;
  }
  fs::path dir_;
};

TEST_F(PostgresReadersTest, DiffOfTwoEpisodesIsTheSame) {
  auto [lite, pg] = both({"diff", "-d", "DB", "set-table-1", "set-table-2", "--wide"}, 1);
  EXPECT_EQ(pg, lite);
  EXPECT_FALSE(lite.empty());
}

// The two backends' databases of the same logs, diffed against each other: nothing differs.
TEST_F(PostgresReadersTest, DiffBetweenTheSqliteFileAndThePostgresDatabaseFindsNothing) {
  ProcessResult r = run_cramq({"diff", *sqlite_path_, *url_, "--wide"});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("5 pairs compared, 0 differ; 0 only in A, 0 only in B"), std::string::npos) << r.out;
}

TEST_F(PostgresReadersTest, TimelinePagesAreTheSame) {
  for (const char* format : {"svg", "html"}) {
    const std::string lite = (dir_ / (std::string("lite.") + format)).string();
    const std::string pg = (dir_ / (std::string("pg.") + format)).string();
    ProcessResult a = run_cramq({"timeline", "-d", *sqlite_path_, "set-table-2", "-o", lite});
    ProcessResult b = run_cramq({"timeline", "-d", *url_, "set-table-2", "-o", pg});
    ASSERT_EQ(a.exit_code, 0) << a.err;
    ASSERT_EQ(b.exit_code, 0) << b.err;
    EXPECT_EQ(unnamed(read(pg), *url_), unnamed(read(lite), *sqlite_path_)) << format;
    EXPECT_NE(read(pg).find("set-table-2"), std::string::npos);
  }
}

TEST_F(PostgresReadersTest, StatsAreTheSame) {
  auto [lite, pg] = both({"stats", "DB"});
  EXPECT_EQ(pg, lite);
  EXPECT_NE(lite.find("navigate"), std::string::npos) << lite;
}

// Designator ids are each backend's own: the facts name them by episode UUID and log id, sorted.
TEST_F(PostgresReadersTest, PrologExportIsTheSameWithPoses) {
  const std::string lite = (dir_ / "lite.pl").string();
  const std::string pg = (dir_ / "pg.pl").string();
  ProcessResult a = run_cramq({"export", "--prolog", "-d", *sqlite_path_, "-o", lite});
  ProcessResult b = run_cramq({"export", "--prolog", "-d", *url_, "-o", pg});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto lite_designators = designators(*sqlite_path_);
  const auto pg_designators = designators(*url_);
  auto facts = [](const std::string& text, const std::map<std::string, std::string>& names) {
    static const std::regex kDesig("desig\\(([0-9]+)\\)");
    std::vector<std::string> lines;
    std::istringstream in(std::regex_replace(text, kDesig, "Desig#$1"));
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return named(lines, names);
  };
  const std::vector<std::string> pg_facts = facts(read(pg), pg_designators);
  EXPECT_EQ(pg_facts, facts(read(lite), lite_designators));
  EXPECT_GT(pg_facts.size(), 10000u);
  EXPECT_TRUE(std::any_of(pg_facts.begin(), pg_facts.end(),
                          [](const std::string& l) { return l.starts_with("pose("); }));
  EXPECT_TRUE(std::any_of(pg_facts.begin(), pg_facts.end(), [](const std::string& l) {
    return l.starts_with("designator_value(") && l.find("Desig(") != std::string::npos;
  }));
}

TEST_F(PostgresReadersTest, CheckHtmlPagesAreTheSame) {
  const fs::path lite = dir_ / "lite";
  const fs::path pg = dir_ / "pg";
  ProcessResult a = run_cramq({"check", *sqlite_path_, "--html", lite.string(), "--format", "json"});
  ProcessResult b = run_cramq({"check", *url_, "--html", pg.string(), "--format", "json"});
  ASSERT_EQ(a.exit_code, 1) << a.err;
  ASSERT_EQ(b.exit_code, 1) << b.err;
  std::vector<std::string> pages;
  for (const auto& entry : fs::directory_iterator(lite)) pages.push_back(entry.path().filename().string());
  std::sort(pages.begin(), pages.end());
  ASSERT_GE(pages.size(), 6u);  // five episodes and the index
  for (const std::string& page : pages) {
    ASSERT_TRUE(fs::exists(pg / page)) << page;
    EXPECT_EQ(unnamed(read(pg / page), *url_), unnamed(read(lite / page), *sqlite_path_)) << page;
  }
}

TEST_F(PostgresReadersTest, ReplAnswersAndExplainsTheSame) {
  ProcessOptions options;
  options.input = "?- TaskGoal(t, Achieve(ObjectInHand(o))), TaskOutcome(t, s).\n:why 1\n";
  ProcessResult lite = run_cramq({"repl", *sqlite_path_}, options);
  ProcessResult pg = run_cramq({"repl", *url_}, options);
  ASSERT_EQ(lite.exit_code, 0) << lite.err;
  ASSERT_EQ(pg.exit_code, 0) << pg.err;
  EXPECT_EQ(renamed(pg.out, designators(*url_)), renamed(lite.out, designators(*sqlite_path_)));
  EXPECT_EQ(pg.err, lite.err);
  EXPECT_NE(lite.out.find("answer 1:"), std::string::npos) << lite.out << lite.err;
  EXPECT_NE(lite.out.find("Butter1"), std::string::npos) << lite.out;
}

// `query --why` (#19) on PostgreSQL: the same explanation, line for line, as on the SQLite file, for
// the paper's questions. Where two designators are witnesses alike, the explanation cites the first
// its backend finds (designator ids are each backend's own), so designators are compared as `Desig`.
TEST_F(PostgresReadersTest, WhyExplainsTheSameAsOnSqlite) {
  for (const char* q : kPaperQueries) {
    auto [lite, pg] = both({"query", "-d", "DB", "--why", "-e", q});
    EXPECT_EQ(any_designator(pg), any_designator(lite)) << q;
    EXPECT_NE(lite.find("answer 1:"), std::string::npos) << q << "\n" << lite;
  }
}

}  // namespace
}  // namespace cramq::testing::pg
