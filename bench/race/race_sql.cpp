// The SQL side of the race (bench/race/run.sh): hand-written SQL (bench/race/sql/qN.sql) and the
// compiled Datalog (bench/race/dl/qN.dl through cramq's QueryEngine, in-process), on one database.
//
//   race_sql DB SQL_DIR DL_DIR QUERY_TIMES_CSV QUERY_TIMES_NAMED_CSV RUNS [TIMEOUT_S [PERMUTED]]
//
// SQL_DIR may be a colon-separated list: each query's .sql is read from the first that has it (a
// corpus's own tuning, then the common one).
// QUERY_TIMES_CSV has rows `episode,t` (episode id, ns), which hand-written SQL reads from the temp table
// query_times; QUERY_TIMES_NAMED_CSV has the same times as Datalog constants (`"set-table-7",123ns`),
// which the engine loads as the user relation QueryTime (as `cramq query --facts` does). Prints one line per
// measurement:
//   <side> <query> <median ms> <answer rows> <runs> <SQLite virtual-machine steps of the last run>
// Every run steps through all rows and reads every column (numbers as numbers, text as text).
// TIMEOUT_S (default 60) bounds each compiled run. PERMUTED (default q1,q2,q3) names the queries whose
// first rule is also run in every order of its body (issue 13), one line each:
//   perm <query> <orders> <distinct SQL> <timeouts> <errors> <answer disagreements>
//        <best ms> <best rows> <best steps> <best order> <worst ms|timeout> <worst rows> <worst steps>
//        <worst order> <largest timeout ms>
// Each order runs once, bounded by 10x the fastest order so far (at least 0.25 s, at most TIMEOUT_S);
// orders that compile to the same SQL share one run; the best and the worst order then run RUNS times
// for their medians. Last, every standard-library predicate is compiled (plan included) RUNS times:
//   compile <predicate> <median ms>
#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "cramq/core/process_memory.h"
#include "cramq/datalog/engine.h"
#include "cramq/store/pose_samples.h"
#include "permutations.h"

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

// The file `name` in the first directory of the colon-separated list `dirs` that has it.
std::string read_first(const std::string& dirs, const std::string& name) {
  std::stringstream list(dirs);
  std::string dir;
  while (std::getline(list, dir, ':')) {
    std::ifstream in(dir + "/" + name);
    if (in) return read_file(dir + "/" + name);
  }
  return {};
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

struct Trial {
  double ms = 0.0;
  long long rows = -1, vm_steps = 0;
  bool timeout = false, error = false;
};

// One run of `program`; a timeout or an error is marked, not printed.
Trial run_once(cramq::datalog::QueryEngine& engine, const std::string& program, const std::string& name) {
  Trial trial;
  const double t0 = now_ms();
  auto result = engine.run(program, name, {});
  trial.ms = now_ms() - t0;
  if (!result) {
    trial.timeout = result.status().code() == cramq::StatusCode::kTimeout;
    trial.error = !trial.timeout;
    return trial;
  }
  trial.rows = static_cast<long long>(result->rows.size());
  trial.vm_steps = result->vm_steps;
  return trial;
}

// The median of `runs` runs (the steps and rows of the last).
Trial run_median(cramq::datalog::QueryEngine& engine, const std::string& program, const std::string& name,
                 int runs) {
  std::vector<double> times;
  Trial trial;
  for (int i = 0; i < runs; ++i) {
    trial = run_once(engine, program, name);
    times.push_back(trial.ms);
    if (trial.timeout || trial.error) return trial;
  }
  trial.ms = median(times);
  return trial;
}

std::string order_text(const std::vector<std::size_t>& order) {
  std::string text;
  for (std::size_t i : order) text += (text.empty() ? "" : ",") + std::to_string(i + 1);
  return text;
}

// Engines that differ only in their timeout, opened on first use (the timeout is an engine option).
class EnginesByTimeout {
 public:
  EnginesByTimeout(std::string db, cramq::datalog::EngineOptions options)
      : db_(std::move(db)), options_(std::move(options)) {}
  cramq::datalog::QueryEngine* get(double seconds) {
    auto& engine = engines_[seconds];
    if (!engine) {
      cramq::datalog::EngineOptions options = options_;
      options.timeout_seconds = seconds;
      auto database = cramq::store::Database::open(db_, cramq::store::OpenMode::kReadOnly);
      if (!database) return nullptr;
      auto opened = cramq::datalog::QueryEngine::open(std::move(*database), options);
      if (!opened) return nullptr;
      engine = std::move(*opened);
    }
    return engine.get();
  }

 private:
  std::string db_;
  cramq::datalog::EngineOptions options_;
  std::map<double, std::unique_ptr<cramq::datalog::QueryEngine>> engines_;
};

// Every order of the first rule's body of `program` (see the file comment).
void permute(EnginesByTimeout& engines, cramq::datalog::QueryEngine& main_engine, const std::string& q,
             const std::string& program, double as_written_ms, double max_timeout_s, int runs) {
  const cramq::bench::BodyOrders orders = cramq::bench::split_first_rule(program);
  if (orders.literals.empty()) return;
  std::vector<std::size_t> order(orders.literals.size());
  std::iota(order.begin(), order.end(), 0);
  std::map<std::string, Trial> by_sql;
  long long count = 0, timeouts = 0, errors = 0, disagree = 0, reference_rows = -1;
  double best_ms = as_written_ms > 0 ? as_written_ms : 1e18, largest_timeout = 0;
  Trial best, worst;
  std::vector<std::size_t> best_order, worst_order;
  do {
    ++count;
    const std::string text = orders.program_with(order);
    auto sql = main_engine.compile_sql(text, q + ".dl", {});
    if (!sql) {
      ++errors;
      continue;
    }
    auto found = by_sql.find(*sql);
    Trial trial;
    if (found != by_sql.end()) {
      trial = found->second;
    } else {
      double limit = 0.25;
      while (limit < max_timeout_s && limit * 1000.0 < 10.0 * best_ms) limit *= 2;
      limit = std::min(limit, max_timeout_s);
      cramq::datalog::QueryEngine* engine = engines.get(limit);
      if (engine == nullptr) return;
      trial = run_once(*engine, text, q + ".dl");
      if (trial.timeout) {
        trial.ms = limit * 1000.0;
        largest_timeout = std::max(largest_timeout, trial.ms);
      }
      by_sql.emplace(*sql, trial);
    }
    if (trial.error) {
      ++errors;
      continue;
    }
    if (trial.timeout) ++timeouts;
    if (!trial.timeout) {
      if (reference_rows < 0) reference_rows = trial.rows;
      if (trial.rows != reference_rows) ++disagree;
      best_ms = std::min(best_ms, trial.ms);
    }
    if (!trial.timeout && (best_order.empty() || trial.ms < best.ms)) {
      best = trial;
      best_order = order;
    }
    if (worst_order.empty() || (trial.timeout && !worst.timeout) ||
        (trial.timeout == worst.timeout && trial.ms > worst.ms)) {
      worst = trial;
      worst_order = order;
    }
  } while (std::next_permutation(order.begin(), order.end()));
  if (!best_order.empty()) best = run_median(main_engine, orders.program_with(best_order), q + ".dl", runs);
  if (!worst_order.empty() && !worst.timeout) {
    worst = run_median(main_engine, orders.program_with(worst_order), q + ".dl", runs);
  }
  std::printf("perm %s %lld %zu %lld %lld %lld %.3f %lld %lld %s %s %lld %lld %s %.0f\n", q.c_str(), count,
              by_sql.size(), timeouts, errors, disagree, best.ms, best.rows, best.vm_steps,
              order_text(best_order).c_str(), worst.timeout ? "timeout" : std::to_string(worst.ms).c_str(),
              worst.rows, worst.vm_steps, order_text(worst_order).c_str(), largest_timeout);
  std::fflush(stdout);
}

// Compile time (plan included) of every standard-library predicate, printed as `compile NAME MS`.
void compile_library(cramq::datalog::QueryEngine& engine, int runs) {
  auto predicates = engine.predicates();
  if (!predicates) return;
  for (const auto& p : *predicates) {
    if (p.builtin || p.file.find("/lib/") == std::string::npos) continue;
    cramq::datalog::RunOptions options;
    options.predicate = p.name;
    std::vector<double> times;
    for (int i = 0; i < std::max(runs, 5); ++i) {
      const double t0 = now_ms();
      auto sql = engine.compile_sql("", "<compile>", options);
      times.push_back(now_ms() - t0);
      if (!sql) {
        std::cerr << "race_sql: compiling " << p.name << ": " << sql.status().to_string() << "\n";
        break;
      }
    }
    std::printf("compile %s %.3f\n", p.name.c_str(), median(times));
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 7 || argc > 9) {
    std::cerr << "usage: race_sql DB SQL_DIR DL_DIR QUERY_TIMES_CSV QUERY_TIMES_NAMED_CSV RUNS [TIMEOUT_S "
                 "[PERMUTED]]\n";
    return 2;
  }
  const std::string db_path = argv[1], sql_dir = argv[2], dl_dir = argv[3], query_times = argv[4];
  const std::string query_times_named = argv[5];
  const int runs = std::max(1, std::atoi(argv[6]));
  const double timeout_s = argc > 7 ? std::max(0.25, std::atof(argv[7])) : 60.0;
  const std::string permuted = argc > 8 ? argv[8] : "q1,q2,q3";
  const std::vector<std::string> queries = {"q1", "q2", "q3", "q4", "q5"};
  cramq::prepare_process_heap();  // as cramq's main does

  sqlite3* db = nullptr;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK ||
      !cramq::store::attach_pose_samples(db) || !load_query_times(db, query_times)) {
    std::cerr << "race_sql: " << db_path << ": " << sqlite3_errmsg(db) << "\n";
    return 2;
  }
  // The connection settings of cramq's QueryEngine (src/datalog/engine.cpp), so that both sides read
  // the file the same way.
  sqlite3_exec(db, cramq::datalog::kReadConnectionSettings, nullptr, nullptr, nullptr);
  for (const std::string& q : queries) {
    const std::string sql = read_first(sql_dir, q + ".sql");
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
  EnginesByTimeout engines(db_path, options);
  cramq::datalog::QueryEngine* engine = engines.get(timeout_s);
  if (engine == nullptr) {
    std::cerr << "race_sql: cannot open " << db_path << " with the engine\n";
    return 3;
  }
  std::map<std::string, double> as_written;
  for (const std::string& q : queries) {
    const Trial trial = run_median(*engine, read_file(dl_dir + "/" + q + ".dl"), q + ".dl", runs);
    if (trial.error) std::cerr << "race_sql: " << q << " failed\n";
    if (trial.timeout) {
      std::printf("compiled %s timeout -1 %d 0\n", q.c_str(), runs);
    } else {
      std::printf("compiled %s %.3f %lld %d %lld\n", q.c_str(), trial.ms, trial.rows, runs, trial.vm_steps);
      as_written[q] = trial.ms;
    }
    std::fflush(stdout);
  }
  for (const std::string& q : queries) {
    if (("," + permuted + ",").find("," + q + ",") == std::string::npos) continue;
    permute(engines, *engine, q, read_file(dl_dir + "/" + q + ".dl"),
            as_written.count(q) ? as_written[q] : 0.0, timeout_s, runs);
  }
  compile_library(*engine, runs);
  return 0;
}
