// `cramq import --decode-thread` decodes on a second thread (#20 item 2): the same database, output and
// exit code as one thread, on recorded logs mixed with a damaged, a torn and a non-log file.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "common/cli_runner.h"
#include "cramq/store/database.h"
#include "store_test_util.h"

namespace cramq::store {
namespace {

using cramq::testing::ProcessResult;
using cramq::testing::run_cramq;
using testing::TempDir;

// Every row of every table, in a fixed order; the import time is the one column that differs.
testing::Rows everything(const std::string& db_path) {
  auto db = Database::open(db_path, OpenMode::kReadOnly);
  EXPECT_TRUE(db.is_ok());
  if (!db.is_ok()) return {};
  sqlite3* h = (*db)->handle();
  testing::Rows out;
  // The stored tables, and the pose samples as every reader sees them.
  for (const auto& table : testing::rows(h,
                                         "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT "
                                         "LIKE 'sqlite_%' UNION ALL SELECT 'poses' ORDER BY 1")) {
    testing::Rows body = testing::rows(h, "SELECT * FROM \"" + table[0] + "\"");
    if (table[0] == "episodes") {
      for (auto& row : body) row.pop_back();  // imported_at
    }
    std::sort(body.begin(), body.end());
    out.push_back({"table " + table[0], std::to_string(body.size())});
    out.insert(out.end(), body.begin(), body.end());
  }
  return out;
}

TEST(ThreadedImport, SameDatabaseOutputAndExitCodeAsOneThread) {  // #20 item 2
  TempDir dir;
  const std::string logs = dir.file("logs");
  ProcessResult rec =
      run_cramq({"record", "--scenario", "set-table", "--episodes", "3", "--pose-rate", "300", "-o", logs});
  ASSERT_EQ(rec.exit_code, 0) << rec.describe();
  std::vector<std::string> recorded;
  for (const auto& e : std::filesystem::directory_iterator(logs)) recorded.push_back(e.path().string());
  std::sort(recorded.begin(), recorded.end());
  ASSERT_EQ(recorded.size(), 3u);
  // Each damaged copy replaces its original (one UUID each).
  std::vector<char> damaged = testing::read_file(recorded[0]);
  for (std::size_t i = damaged.size() / 3; i < damaged.size() / 3 + 32; ++i)
    damaged[i] = static_cast<char>(damaged[i] ^ 0x5a);
  testing::write_file(logs + "/x-damaged.cramlog", damaged);
  std::vector<char> torn = testing::read_file(recorded[1]);
  torn.resize(torn.size() / 2);
  testing::write_file(logs + "/x-torn.cramlog", torn);
  std::filesystem::remove(recorded[0]);
  std::filesystem::remove(recorded[1]);
  testing::write_file(logs + "/x-junk.cramlog", std::vector<char>(500, 'j'));

  const std::string one = dir.file("one.db"), two = dir.file("two.db");
  ProcessResult a = run_cramq({"import", "-d", one, logs});
  ProcessResult b = run_cramq({"import", "--decode-thread", "-d", two, logs});
  EXPECT_EQ(a.exit_code, 2) << a.describe();
  EXPECT_EQ(b.exit_code, a.exit_code) << b.describe();
  EXPECT_EQ(b.err, a.err);
  std::string out_a = a.out, out_b = b.out;
  out_a.resize(out_a.rfind("database "));
  out_b.resize(out_b.rfind("database "));
  EXPECT_EQ(out_b, out_a);
  // The damaged log's error names the file and the byte offset; the non-log imported nothing.
  EXPECT_NE(b.err.find("cramq import: error: " + logs + "/x-damaged.cramlog: damaged: "), std::string::npos)
      << b.err;
  EXPECT_NE(b.err.find(" byte "), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("cramq import: error: " + logs + "/x-junk.cramlog: not a cramq log"),
            std::string::npos)
      << b.err;
  EXPECT_NE(b.out.find("3 imported, 0 already present, 1 failed"), std::string::npos) << b.out;

  const testing::Rows rows_one = everything(one);
  ASSERT_GT(rows_one.size(), 10000u);
  EXPECT_TRUE(rows_one == everything(two));
}

}  // namespace
}  // namespace cramq::store
