// The SQL side of the race (bench/race/run.sh): hand-written SQL (bench/race/sql/qN.sql) and the
// compiled Datalog (bench/race/dl/qN.dl through cramq's QueryEngine, in-process), on one database.
//
//   race_sql DB SQL_DIR DL_DIR QUERY_TIMES_CSV QUERY_TIMES_NAMED_CSV RUNS
//
// QUERY_TIMES_CSV has rows `episode,t` (episode id, ns), which hand-written SQL reads from the temp table
// query_times; QUERY_TIMES_NAMED_CSV has the same times as Datalog constants (`"set-table-7",123ns`),
// which the engine loads as the user relation QueryTime (as `cramq query --facts` does). Prints one line per
// measurement:
//   <side> <query> <median ms> <answer rows> <runs> <SQLite virtual-machine steps of the last run>
// Every run steps through all rows and reads every column (numbers as numbers, text as text).
#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cramq/core/process_memory.h"
#include "cramq/datalog/engine.h"

namespace {

double now_ms() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double, std::milli>(clock::now().time_since_epoch()).count();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

bool load_query_times(sqlite3* db, const std::string& csv) {
  if (sqlite3_exec(db, "CREATE TEMP TABLE query_times (episode INTEGER NOT NULL, t INTEGER NOT NULL)",
                   nullptr, nullptr, nullptr) != SQLITE_OK) {
    return false;
  }
  sqlite3_stmt* insert = nullptr;
  sqlite3_prepare_v2(db, "INSERT INTO query_times VALUES (?, ?)", -1, &insert, nullptr);
  std::ifstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    long long episode = 0, t = 0;
    if (std::sscanf(line.c_str(), "%lld,%lld", &episode, &t) != 2) continue;  // header
    sqlite3_bind_int64(insert, 1, episode);
    sqlite3_bind_int64(insert, 2, t);
    sqlite3_step(insert);
    sqlite3_reset(insert);
  }
  sqlite3_finalize(insert);
  return sqlite3_exec(db, "CREATE INDEX temp.query_times_by_episode ON query_times (episode, t)", nullptr,
                      nullptr, nullptr) == SQLITE_OK;
}

// A checksum over everything read, printed at the end so that the reads cannot be optimized away.
std::size_t g_sink = 0;

// Runs `sql` once; returns the number of rows or -1 on error, and the statement's VM steps.
long long run_sql(sqlite3* db, const std::string& sql, long long& vm_steps) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
    std::cerr << "race_sql: " << sqlite3_errmsg(db) << "\n";
    return -1;
  }
  long long rows = 0;
  std::size_t bytes = 0;
  int rc;
  while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) {
    const int n = sqlite3_column_count(stmt);
    for (int i = 0; i < n; ++i) {
      // Each value in its own type, as a client binding results would read it.
      switch (sqlite3_column_type(stmt, i)) {
        case SQLITE_INTEGER:
          bytes += static_cast<std::size_t>(sqlite3_column_int64(stmt, i) & 1);
          break;
        case SQLITE_FLOAT:
          bytes += sqlite3_column_double(stmt, i) > 0 ? 1 : 0;
          break;
        case SQLITE_NULL:
          break;
        default:
          bytes += static_cast<std::size_t>(sqlite3_column_bytes(stmt, i));
          break;
      }
    }
    ++rows;
  }
  if (rc != SQLITE_DONE) {
    std::cerr << "race_sql: " << sqlite3_errmsg(db) << "\n";
    rows = -1;
  }
  vm_steps = sqlite3_stmt_status(stmt, SQLITE_STMTSTATUS_VM_STEP, 0);
  sqlite3_finalize(stmt);
  // Keeps the text conversions from being optimized away.
  g_sink += bytes;
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 7) {
    std::cerr << "usage: race_sql DB SQL_DIR DL_DIR QUERY_TIMES_CSV QUERY_TIMES_NAMED_CSV RUNS\n";
    return 2;
  }
  const std::string db_path = argv[1], sql_dir = argv[2], dl_dir = argv[3], query_times = argv[4];
  const std::string query_times_named = argv[5];
  const int runs = std::max(1, std::atoi(argv[6]));
  const std::vector<std::string> queries = {"q1", "q2", "q3", "q4", "q5"};
  cramq::prepare_process_heap();  // as cramq's main does

  sqlite3* db = nullptr;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK ||
      !load_query_times(db, query_times)) {
    std::cerr << "race_sql: " << db_path << ": " << sqlite3_errmsg(db) << "\n";
    return 2;
  }
  // The connection settings of cramq's QueryEngine (src/datalog/engine.cpp), so that both sides read
  // the file the same way.
  sqlite3_exec(db, cramq::datalog::kReadConnectionSettings, nullptr, nullptr, nullptr);
  for (const std::string& q : queries) {
    const std::string sql = read_file(sql_dir + "/" + q + ".sql");
    std::vector<double> times;
    long long rows = 0, vm_steps = 0;
    for (int i = 0; i < runs; ++i) {
      const double t0 = now_ms();
      rows = run_sql(db, sql, vm_steps);
      times.push_back(now_ms() - t0);
      if (rows < 0) break;
    }
    std::printf("hand %s %.3f %lld %d %lld\n", q.c_str(), median(times), rows, runs, vm_steps);
    std::fflush(stdout);
  }
  sqlite3_close(db);
  std::fprintf(stderr, "race_sql: checksum of the answers read: %zu\n", g_sink);

  cramq::datalog::EngineOptions options;
  options.facts.push_back({"QueryTime", query_times_named});
  auto engine = cramq::datalog::QueryEngine::open(db_path, options);
  if (!engine) {
    std::cerr << "race_sql: " << engine.status().to_string() << "\n";
    return 3;
  }
  for (const std::string& q : queries) {
    const std::string program = read_file(dl_dir + "/" + q + ".dl");
    std::vector<double> times;
    long long rows = -1, vm_steps = 0;
    for (int i = 0; i < runs; ++i) {
      const double t0 = now_ms();
      auto result = (*engine)->run(program, q + ".dl", {});
      times.push_back(now_ms() - t0);
      if (!result) {
        std::cerr << "race_sql: " << q << ": " << result.status().to_string() << "\n";
        rows = -1;
        break;
      }
      rows = static_cast<long long>(result->rows.size());
      vm_steps = result->vm_steps;
    }
    std::printf("compiled %s %.3f %lld %d %lld\n", q.c_str(), median(times), rows, runs, vm_steps);
    std::fflush(stdout);
  }
  return 0;
}
