// Helpers for the store tests: a temporary directory, rows of a query as strings, and log writing
// through the real cramq::log::Writer.
#pragma once

#include <sqlite3.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/temp_dir.h"
#include "cramq/log/writer.h"

namespace cramq::store::testing {

// TempDir (tests/common/temp_dir.h) with the store tests' prefix.
class TempDir : public cramq::testing::TempDir {
 public:
  TempDir() : cramq::testing::TempDir("cramq-store-test") {}
};

using Rows = std::vector<std::vector<std::string>>;

// Every row of `sql`, each column as text ("NULL" for NULL).
inline Rows rows(sqlite3* db, const std::string& sql) {
  Rows out;
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
    ADD_FAILURE() << "bad test SQL: " << sqlite3_errmsg(db) << "\n" << sql;
    return out;
  }
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    std::vector<std::string> row;
    for (int i = 0; i < sqlite3_column_count(stmt); ++i) {
      const unsigned char* text = sqlite3_column_text(stmt, i);
      row.emplace_back(text != nullptr ? reinterpret_cast<const char*>(text) : "NULL");
    }
    out.push_back(std::move(row));
  }
  sqlite3_finalize(stmt);
  return out;
}

inline std::int64_t count(sqlite3* db, const std::string& sql) {
  Rows r = rows(db, sql);
  return r.empty() ? -1 : std::stoll(r[0][0]);
}

// Row counts of every table of the schema, for "nothing changed" checks.
inline std::vector<std::int64_t> table_counts(sqlite3* db) {
  std::vector<std::int64_t> counts;
  for (const char* table : {"episodes",
                            "terms",
                            "term_args",
                            "term_poses",
                            "tasks",
                            "task_closure",
                            "task_status",
                            "failures",
                            "failure_attributes",
                            "fluents",
                            "designators",
                            "designator_properties",
                            "designator_equates",
                            "designator_newest",
                            "designator_chain",
                            "designator_values",
                            "occasions",
                            "events",
                            "poses",
                            "annotations"}) {
    counts.push_back(count(db, std::string("SELECT count(*) FROM ") + table));
  }
  return counts;
}

inline log::WriterOptions writer_options(const std::string& path) {
  log::WriterOptions options;
  options.path = path;
  options.flush_interval = std::chrono::milliseconds(5);
  options.chunk_bytes = 4 << 10;  // many small chunks, so that damage tests have chunks to lose
  return options;
}

inline log::EpisodeInfo episode_info(std::uint8_t seed, const std::string& metadata = "{}") {
  log::EpisodeInfo info;
  for (std::size_t i = 0; i < info.uuid.size(); ++i) info.uuid[i] = static_cast<std::uint8_t>(seed + i);
  info.uuid[6] = 0x40;
  info.wall_clock_start_ns = 1'700'000'000'000'000'000 + seed;
  info.metadata_json = metadata;
  return info;
}

inline std::vector<char> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
inline void write_file(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// A pose-heavy log of `tasks` top-level tasks with two children each and `poses` Robot samples at
// 100 Hz (10 ms apart), closed properly.
inline void write_pose_log(const std::string& path, std::uint8_t seed, int tasks, int poses) {
  auto w = log::Writer::open(writer_options(path), episode_info(seed, R"({"name":"poses"})"));
  ASSERT_TRUE(w) << w.status().to_string();
  log::Writer& writer = **w;
  const log::SymbolId robot = writer.symbol("Robot");
  const log::SymbolId routine = writer.symbol("navigate");
  for (int i = 0; i < tasks; ++i) {
    log::TaskId top = writer.new_task_id();
    writer.task_begin(top, log::kNoTask, routine, writer.term(Term::atom("Wander")), i * 100);
    for (int c = 0; c < 2; ++c) {
      log::TaskId child = writer.new_task_id();
      writer.task_begin(child, top, routine, log::kNoTerm, i * 100 + 10 + c);
      writer.task_end(child, log::TaskStatus::kDone, log::kNoTerm, i * 100 + 20 + c);
    }
    writer.task_end(top, log::TaskStatus::kDone, log::kNoTerm, i * 100 + 50);
  }
  for (int i = 0; i < poses; ++i) {
    writer.pose(robot, static_cast<TimeNs>(i) * 10'000'000, Eigen::Vector3d(i * 0.01, 1.0, 0.0),
                Eigen::Quaterniond::Identity());
  }
  ASSERT_TRUE(writer.close()) << writer.status().to_string();
}

}  // namespace cramq::store::testing
