// Shared by the btcpp tests: where the real files are, and an independent reading of a .btdb.
#pragma once

#include <sqlite3.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace cramq::btcpp::testing {

// The BehaviorTree.CPP files written by its own loggers (see their README): shared/ beside the source
// tree (a CI clone), or beside the directory of git worktrees that holds it.
inline std::filesystem::path real_logs() {
  const std::filesystem::path source(CRAMQ_SOURCE_DIR);
  for (const auto& base : {source / "..", source / ".." / ".."}) {
    const auto dir = base / "shared" / "real-logs" / "btcpp";
    if (std::filesystem::exists(dir / "README.md")) return dir.lexically_normal();
  }
  return (source / ".." / "shared" / "real-logs" / "btcpp").lexically_normal();
}

#define CRAMQ_REQUIRE_BT_LOGS()                                                                  \
  if (!std::filesystem::exists(::cramq::btcpp::testing::real_logs() / "README.md"))              \
  GTEST_SKIP() << "no BehaviorTree.CPP sample files at " << ::cramq::btcpp::testing::real_logs() \
               << " (the shared/ folder beside the source tree)"

inline std::vector<std::string> files(const std::filesystem::path& dir, const std::string& ext) {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ext) out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Activations per node uid, counted straight from SqliteLogger's Transitions table: a row that leaves
// IDLE (the node's previous row, by timestamp, is IDLE or there is none).
// A file with a hot journal (the crashed run) is read from a copy that SQLite rolls back, so that
// only committed rows count. `scratch` is a directory for that copy.
inline std::map<std::int64_t, std::int64_t> activations_in_btdb(const std::string& path,
                                                                const std::filesystem::path& scratch) {
  std::map<std::int64_t, std::int64_t> counts;
  sqlite3* db = nullptr;
  std::string file = path;
  if (std::filesystem::exists(path + "-journal")) {
    file = (scratch / std::filesystem::path(path).filename()).string();
    std::filesystem::copy_file(path, file, std::filesystem::copy_options::overwrite_existing);
    std::filesystem::copy_file(path + "-journal", file + "-journal",
                               std::filesystem::copy_options::overwrite_existing);
    std::filesystem::permissions(file, std::filesystem::perms::owner_write,
                                 std::filesystem::perm_options::add);
    std::filesystem::permissions(file + "-journal", std::filesystem::perms::owner_write,
                                 std::filesystem::perm_options::add);
  }
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK &&
      sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return counts;
  }
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db,
                     "SELECT node_uid, count(*) FROM (SELECT node_uid, state, lag(state, 1, 0) OVER "
                     "(PARTITION BY session_id, node_uid ORDER BY timestamp) AS prev FROM Transitions) "
                     "WHERE state != 0 AND prev = 0 GROUP BY node_uid",
                     -1, &stmt, nullptr);
  while (sqlite3_step(stmt) == SQLITE_ROW)
    counts[sqlite3_column_int64(stmt, 0)] = sqlite3_column_int64(stmt, 1);
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return counts;
}

}  // namespace cramq::btcpp::testing
