// #13 item 4 (compile part): --timeout covers compilation. A program of 20,000 one-fact predicates
// compiles past a tiny deadline, and the run stops with a timeout that says it was compiling, not
// with an answer or an internal error.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "cramq/datalog/engine.h"
#include "kitchen_db.h"

namespace cramq::datalog::testing {
namespace {

TEST(CompileCost, TheDeadlineStopsCompilation) {
  std::string path;
  {
    FixtureDb db(fixture_db_path("compile_deadline"));
    build_kitchen(db);
    path = db.path();
  }
  EngineOptions options;
  options.timeout_seconds = 1e-6;
  auto engine = open_engine_at(path, options);
  ASSERT_TRUE(engine) << engine.status().message();
  std::string program;
  for (int i = 0; i < 20000; ++i) program += "P" + std::to_string(i) + "(" + std::to_string(i) + ").\n";
  program += "?- P19999(x).";
  auto r = (*engine)->run(program, "<many>", RunOptions{});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::kTimeout);
  EXPECT_THAT(r.status().message(), ::testing::HasSubstr("while compiling"));
}

TEST(CompileCost, WithoutADeadlineTheSameProgramAnswers) {
  std::string path;
  {
    FixtureDb db(fixture_db_path("compile_no_deadline"));
    build_kitchen(db);
    path = db.path();
  }
  auto engine = open_engine_at(path, EngineOptions{});
  ASSERT_TRUE(engine) << engine.status().message();
  std::string program;
  for (int i = 0; i < 2000; ++i) program += "P" + std::to_string(i) + "(" + std::to_string(i) + ").\n";
  program += "?- P1999(x).";
  auto r = (*engine)->run(program, "<many>", RunOptions{});
  ASSERT_TRUE(r) << r.status().message();
  ASSERT_EQ(r->rows.size(), 1u);
  EXPECT_EQ(r->rows[0].back().text, "1999");
}

}  // namespace
}  // namespace cramq::datalog::testing
