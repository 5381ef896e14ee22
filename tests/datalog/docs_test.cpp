// Every ```datalog block of docs/query-language.md compiles and answers on the kitchen trace: the
// documentation's examples are tests.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "kitchen_db.h"

namespace cramq::datalog::testing {
namespace {

std::vector<std::pair<int, std::string>> datalog_blocks() {
  std::ifstream in(std::string(CRAMQ_SOURCE_DIR) + "/docs/query-language.md");
  std::vector<std::pair<int, std::string>> blocks;
  std::string line, current;
  int line_no = 0, start = 0;
  bool inside = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!inside && line == "```datalog") {
      inside = true;
      start = line_no;
      current.clear();
    } else if (inside && line == "```") {
      inside = false;
      blocks.emplace_back(start, current);
    } else if (inside) {
      current += line + "\n";
    }
  }
  return blocks;
}

TEST(DocsTest, EveryDatalogExampleOfTheLanguageDocAnswers) {
  {
    FixtureDb db(fixture_db_path("docs"));
    build_kitchen(db);
  }
  auto engine = open_engine(std::string(CRAMQ_BINARY_DIR) + "/test-dbs/docs.db");
  ASSERT_NE(engine, nullptr);
  auto blocks = datalog_blocks();
  ASSERT_GE(blocks.size(), 15u);
  for (const auto& [line, program] : blocks) {
    auto result = engine->run(program, "docs/query-language.md", RunOptions{});
    ASSERT_TRUE(result.is_ok()) << "example at docs/query-language.md:" << line << "\n"
                                << result.status().message();
    EXPECT_FALSE(result->rows.empty()) << "example at docs/query-language.md:" << line << " has no answers";
  }
}

}  // namespace
}  // namespace cramq::datalog::testing
