// The random programs of tests/datalog/differential_test.cpp (random_programs.h) answered on
// PostgreSQL and on SQLite: every relation of every program the same. differential_test checks the
// SQLite answers against a naive evaluator, so these are checked against it too. The first 100 seeds
// by default (about 40 s: each run is tens of round trips to the server, most of them the temp
// tables of the program's own terms); CRAMQ_PG_RANDOM_PROGRAMS=1000 runs all of differential_test's.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "cramq/datalog/engine.h"
#include "cramq/store/database.h"
#include "datalog/random_programs.h"
#include "pg_test_util.h"

namespace cramq::testing::pg {
namespace {

namespace fs = std::filesystem;
using datalog::QueryEngine;

// An engine without the standard library on an empty cramq database at `where` (created first).
std::unique_ptr<QueryEngine> empty_engine(const std::string& where) {
  {
    auto created = store::Database::open(where, store::OpenMode::kCreate);
    EXPECT_TRUE(created.is_ok()) << created.status().message();
    if (!created) return nullptr;
  }
  auto db = store::Database::open(where, store::OpenMode::kReadOnly);
  EXPECT_TRUE(db.is_ok()) << db.status().message();
  if (!db) return nullptr;
  datalog::EngineOptions options;
  options.load_library = false;
  auto engine = QueryEngine::open(std::move(*db), options);
  EXPECT_TRUE(engine.is_ok()) << engine.status().message();
  return engine ? std::move(*engine) : nullptr;
}

std::set<std::vector<std::string>> relation(const datalog::QueryResult& result) {
  std::set<std::vector<std::string>> out;
  for (const auto& row : result.rows) {
    std::vector<std::string> t;
    for (std::size_t i = 1; i < row.size(); ++i) t.push_back(row[i].text);
    out.insert(t);
  }
  return out;
}

TEST(PostgresRandomPrograms, AnswerAsOnSqlite) {
  const std::string path =
      std::string(CRAMQ_BINARY_DIR) + "/test-dbs/pg_random_" + std::to_string(::getpid()) + ".db";
  fs::create_directories(fs::path(path).parent_path());
  fs::remove(path);
  auto lite = empty_engine(path);
  auto pg = empty_engine(fresh_database("cramq_random_programs"));
  ASSERT_NE(lite, nullptr);
  ASSERT_NE(pg, nullptr);
  unsigned programs = 100;
  if (const char* n = std::getenv("CRAMQ_PG_RANDOM_PROGRAMS")) programs = static_cast<unsigned>(std::atoi(n));
  int compared = 0, rows = 0;
  for (unsigned seed = 1; seed <= programs; ++seed) {
    datalog::testing::Generated g = datalog::testing::Generator(seed).make();
    for (const auto& level : g.levels) {
      for (const std::string& p : level) {
        datalog::RunOptions options;
        options.predicate = p;
        auto expected = lite->run(g.text, "gen.dl", options);
        ASSERT_TRUE(expected.is_ok()) << "seed " << seed << "\n" << g.text << expected.status().message();
        auto actual = pg->run(g.text, "gen.dl", options);
        ASSERT_TRUE(actual.is_ok()) << "seed " << seed << "\n" << g.text << actual.status().message();
        ASSERT_EQ(relation(*actual), relation(*expected)) << "seed " << seed << ", predicate " << p << "\n"
                                                          << g.text;
        ++compared;
        rows += static_cast<int>(expected->rows.size());
      }
    }
  }
  fs::remove(path);
  EXPECT_GE(compared, static_cast<int>(4 * programs));
  std::cout << compared << " relations of " << programs << " programs, " << rows << " rows compared\n";
}

}  // namespace
}  // namespace cramq::testing::pg
