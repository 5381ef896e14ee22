// Golden cases (style.md): `datalog_golden CASE_DIR` compiles CASE_DIR/query.dl against the kitchen
// trace and compares with CASE_DIR/expected.err (the rendered diagnostics), expected.sql (the SQL
// and its parameters) or expected.out (the answer rows). CRAMQ_UPDATE_GOLDEN=1 rewrites the file.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "kitchen_db.h"

namespace fs = std::filesystem;
using namespace cramq::datalog;
using namespace cramq::datalog::testing;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: datalog_golden CASE_DIR\n";
    return 2;
  }
  fs::path dir = argv[1];
  std::string name = dir.parent_path().filename().string() + "_" + dir.filename().string();
  {
    FixtureDb db(fixture_db_path("golden_" + name));
    build_kitchen(db);
  }
  EngineOptions options;
  options.load_library = false;
  auto database = cramq::store::Database::open(
      std::string(CRAMQ_BINARY_DIR) + "/test-dbs/golden_" + name + ".db", cramq::store::OpenMode::kReadOnly);
  if (!database) {
    std::cerr << database.status().to_string() << "\n";
    return 1;
  }
  auto engine = QueryEngine::open(std::move(*database), options);
  if (!engine.is_ok()) {
    std::cerr << engine.status().to_string() << "\n";
    return 1;
  }
  std::string program = read(dir / "query.dl");
  std::string actual;
  fs::path expected_path;
  std::vector<Diagnostic> diags;
  if (fs::exists(dir / "expected.err")) {
    expected_path = dir / "expected.err";
    auto r = (*engine)->run(program, "query.dl", RunOptions{}, &diags);
    if (r.is_ok())
      actual = "(no error)\n";
    else
      actual = render_diagnostics(diags);
  } else if (fs::exists(dir / "expected.sql")) {
    expected_path = dir / "expected.sql";
    auto r = (*engine)->compile_sql(program, "query.dl", RunOptions{}, &diags);
    actual = r.is_ok() ? *r : r.status().message() + "\n";
  } else if (fs::exists(dir / "expected.out")) {
    expected_path = dir / "expected.out";
    auto r = (*engine)->run(program, "query.dl", RunOptions{}, &diags);
    if (!r.is_ok()) {
      actual = r.status().message() + "\n";
    } else {
      for (const auto& row : r->rows) {
        for (std::size_t i = 0; i < row.size(); ++i) actual += (i ? " | " : "") + row[i].text;
        actual += "\n";
      }
    }
  } else {
    std::cerr << dir << ": no expected.err, expected.sql or expected.out\n";
    return 2;
  }
  const char* update = std::getenv("CRAMQ_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    std::ofstream(expected_path, std::ios::binary) << actual;
    std::cout << "updated " << expected_path << "\n";
    return 0;
  }
  std::string expected = read(expected_path);
  if (expected != actual) {
    std::cerr << "golden mismatch in " << expected_path << "\n--- expected\n"
              << expected << "--- actual\n"
              << actual;
    return 1;
  }
  std::cout << "ok " << expected_path << "\n";
  return 0;
}
