// Every ```datalog block of docs/query-language.md compiles and runs on the kitchen trace. That they
// answer is asserted on episodes `cramq record` writes (names_test.cpp), whose names the examples use.
#include <gtest/gtest.h>

#include "docs_examples.h"
#include "kitchen_db.h"

namespace cramq::datalog::testing {
namespace {

TEST(DocsTest, EveryDatalogExampleOfTheLanguageDocRuns) {
  {
    FixtureDb db(fixture_db_path("docs"));
    build_kitchen(db);
  }
  auto engine = open_engine(std::string(CRAMQ_BINARY_DIR) + "/test-dbs/docs.db");
  ASSERT_NE(engine, nullptr);
  auto blocks = docs_datalog_examples();
  ASSERT_GE(blocks.size(), 15u);
  for (const auto& [line, program] : blocks) {
    auto result = engine->run(program, "docs/query-language.md", RunOptions{});
    ASSERT_TRUE(result.is_ok()) << "example at docs/query-language.md:" << line << "\n"
                                << result.status().message();
  }
}

}  // namespace
}  // namespace cramq::datalog::testing
