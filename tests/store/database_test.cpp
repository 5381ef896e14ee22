// Database::open: schema creation, version checks, WAL, temporary databases.
#include "cramq/store/database.h"
#include "cramq/store/rows.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

namespace cramq::store {
namespace {

class DatabaseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(CRAMQ_BINARY_DIR) / "test-tmp" /
           ("store-db-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  static std::int64_t query_int(sqlite3* db, const char* sql) {
    sqlite3_stmt* stmt = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
    std::int64_t v = -1;
    if (sqlite3_step(stmt) == SQLITE_ROW) v = sqlite3_column_int64(stmt, 0);
    sqlite3_finalize(stmt);
    return v;
  }
  static std::string query_text(sqlite3* db, const char* sql) {
    sqlite3_stmt* stmt = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
    std::string v;
    if (sqlite3_step(stmt) == SQLITE_ROW) v = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
    sqlite3_finalize(stmt);
    return v;
  }

  std::filesystem::path dir_;
};

TEST_F(DatabaseTest, CreateWritesSchemaAndVersionInWalMode) {
  auto db = Database::open(path("a.db"), OpenMode::kCreate);
  ASSERT_TRUE(db) << db.status().to_string();
  EXPECT_EQ(query_int((*db)->handle(), "PRAGMA user_version"), kSchemaVersion);
  EXPECT_EQ(query_text((*db)->handle(), "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(query_int((*db)->handle(),
                      "SELECT count(*) FROM sqlite_master WHERE name = 'pose_blocks_by_frame_time'"),
            1);
  EXPECT_EQ((*db)->path(), path("a.db"));
}

// A file still in rollback mode whose write lock another connection holds: the WAL switch cannot
// run until that lock goes, and SQLite reports it busy at once rather than waiting (what two
// importers creating one new file met). Opening waits for the lock instead of failing.
TEST_F(DatabaseTest, OpeningWaitsForAWriteLockBeforeSwitchingToWal) {
  {
    auto db = Database::open(path("a.db"), OpenMode::kCreate);
    ASSERT_TRUE(db);
    ASSERT_TRUE((*db)->exec("PRAGMA journal_mode = DELETE"));
  }
  sqlite3* holder = nullptr;
  ASSERT_EQ(sqlite3_open(path("a.db").c_str(), &holder), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(holder, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  std::thread release([holder] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    sqlite3_exec(holder, "COMMIT", nullptr, nullptr, nullptr);
  });
  auto db = Database::open(path("a.db"), OpenMode::kReadWrite);
  release.join();
  sqlite3_close(holder);
  ASSERT_TRUE(db) << db.status().to_string();
  EXPECT_EQ(query_text((*db)->handle(), "PRAGMA journal_mode"), "wal");
}

TEST(PostgresPlaceholders, BareAndNumberedPlaceholdersBecomeDollarNumbersOutsideQuotes) {
  EXPECT_EQ(with_postgres_placeholders("SELECT a FROM t WHERE x = ? AND y = ?"),
            "SELECT a FROM t WHERE x = $1 AND y = $2");
  EXPECT_EQ(with_postgres_placeholders("WHERE a = ?2 AND b <= ?1 AND c >= ?2"),
            "WHERE a = $2 AND b <= $1 AND c >= $2");
  EXPECT_EQ(with_postgres_placeholders("WHERE f = 'why?' AND t = ?1"), "WHERE f = 'why?' AND t = $1");
}

TEST_F(DatabaseTest, ReopeningKeepsData) {
  {
    auto db = Database::open(path("a.db"), OpenMode::kCreate);
    ASSERT_TRUE(db);
    ASSERT_TRUE((*db)->exec("INSERT INTO annotations VALUES (1, 'k', 'v', 5)"));
  }
  for (OpenMode mode : {OpenMode::kCreate, OpenMode::kReadWrite, OpenMode::kReadOnly}) {
    auto db = Database::open(path("a.db"), mode);
    ASSERT_TRUE(db) << db.status().to_string();
    EXPECT_EQ(query_int((*db)->handle(), "SELECT count(*) FROM annotations"), 1);
  }
}

TEST_F(DatabaseTest, MissingFileIsNotFoundUnlessCreating) {
  auto ro = Database::open(path("missing.db"), OpenMode::kReadOnly);
  ASSERT_FALSE(ro);
  EXPECT_EQ(ro.status().code(), StatusCode::kNotFound);
  EXPECT_NE(ro.status().message().find("missing.db"), std::string::npos);
  auto rw = Database::open(path("missing.db"), OpenMode::kReadWrite);
  ASSERT_FALSE(rw);
  EXPECT_EQ(rw.status().code(), StatusCode::kNotFound);
  EXPECT_FALSE(std::filesystem::exists(path("missing.db")));
}

TEST_F(DatabaseTest, NewerSchemaVersionIsRefusedWithAdvice) {
  {
    auto db = Database::open(path("a.db"), OpenMode::kCreate);
    ASSERT_TRUE(db);
    ASSERT_TRUE((*db)->exec("PRAGMA user_version = 7"));
  }
  for (OpenMode mode : {OpenMode::kCreate, OpenMode::kReadWrite, OpenMode::kReadOnly}) {
    auto db = Database::open(path("a.db"), mode);
    ASSERT_FALSE(db);
    EXPECT_EQ(db.status().code(), StatusCode::kNotSupported);
    EXPECT_NE(db.status().message().find("schema version 7 is newer than this cramq (" +
                                         std::to_string(kSchemaVersion) + ")"),
              std::string::npos)
        << db.status().message();
    EXPECT_NE(db.status().message().find("re-import"), std::string::npos);
  }
}

TEST_F(DatabaseTest, ForeignSqliteFileIsRefused) {
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path("other.db").c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "CREATE TABLE t (x)", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  auto db = Database::open(path("other.db"), OpenMode::kCreate);
  ASSERT_FALSE(db);
  EXPECT_EQ(db.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(db.status().message().find("not a cramq database"), std::string::npos);
}

TEST_F(DatabaseTest, NonSqliteFileIsRefused) {
  std::ofstream(path("text.db")) << "this is not a database, just some text that is long enough\n";
  auto db = Database::open(path("text.db"), OpenMode::kReadWrite);
  ASSERT_FALSE(db);
  EXPECT_EQ(db.status().code(), StatusCode::kInvalidArgument) << db.status().to_string();
  EXPECT_NE(db.status().message().find("not a cramq database"), std::string::npos);
}

TEST_F(DatabaseTest, ReadOnlyRefusesWrites) {
  { ASSERT_TRUE(Database::open(path("a.db"), OpenMode::kCreate)); }
  auto db = Database::open(path("a.db"), OpenMode::kReadOnly);
  ASSERT_TRUE(db);
  EXPECT_TRUE((*db)->read_only());
  EXPECT_FALSE((*db)->exec("INSERT INTO annotations VALUES (1, 'k', 'v', 5)"));
}

TEST_F(DatabaseTest, TemporaryDatabaseIsDeletedOnClose) {
  std::string file;
  {
    auto db = Database::create_temporary();
    ASSERT_TRUE(db) << db.status().to_string();
    file = (*db)->path();
    EXPECT_TRUE(std::filesystem::exists(file));
    EXPECT_EQ(query_int((*db)->handle(), "PRAGMA user_version"), kSchemaVersion);
    ASSERT_TRUE((*db)->exec("INSERT INTO annotations VALUES (1, 'k', 'v', 5)"));
  }
  EXPECT_FALSE(std::filesystem::exists(file));
  EXPECT_FALSE(std::filesystem::exists(file + "-wal"));
}

TEST_F(DatabaseTest, EmbeddedSchemaIsSchemaSql) {
  std::ifstream in(std::string(CRAMQ_SOURCE_DIR) + "/src/store/schema.sql");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, schema_sql());
}

}  // namespace
}  // namespace cramq::store
