// cramq import benchmark (issue 4): import throughput on >= 10 million events of pose-heavy episodes,
// side by side with SQLite's floor for the same rows. One command prints the whole table:
//
//   build/bench/store/import_bench [--events N] [--episodes K] [--runs R] [--dir DIR]
//
// The logs are generated with the real cramq::log::Writer (one producer thread, default options: zstd,
// 1 MiB chunks), shaped like the executor's episodes: 4 pose frames at 100 Hz (Robot and three objects)
// and, between them, tasks with status changes, occasions, events, fluent changes and designators.
// Rows measured:
//   read only      Reader::next over every log, no SQLite (the decode share of the import)
//   cramq import   import_log for every log into a fresh database (one transaction per episode, every
//                  index of the schema maintained during the insert)
//   floor, rows    the same facts (read back from the imported database beforehand, not timed) inserted
//                  by a minimal loop of prepared INSERTs, one transaction per episode, same schema and
//                  indexes, but one row per pose sample in a plain table with an (episode, frame, t)
//                  index: SQLite's floor for storing a sample as a row
//   floor, blocks  exactly the rows the import stored (pose samples as pose_blocks rows), inserted the
//                  same way: SQLite's floor for cramq's storage
// Each row is the median of --runs runs, each into a new database file.
#include <sqlite3.h>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "cramq/log/reader.h"
#include "cramq/log/writer.h"
#include "cramq/store/database.h"
#include "cramq/store/importer.h"

namespace {

using namespace cramq;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// CPU seconds of this process (user + system). On a shared machine wall time includes waiting for a
// core; CPU time is what the import itself costs, so the table shows both.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "import_bench: %s\n", what.c_str());
  std::exit(1);
}

void check(const Status& status) {
  if (!status) die(status.to_string());
}

// One pose-heavy episode of about `events` events.
std::uint64_t write_episode(const std::string& path, int index, std::uint64_t events) {
  log::WriterOptions options;
  options.path = path;
  log::EpisodeInfo info;
  info.metadata_json = R"({"name":"bench-)" + std::to_string(index) + R"(","scenario":"set-table"})";
  auto opened = log::Writer::open(options, info);
  if (!opened) die(opened.status().to_string());
  log::Writer& w = **opened;
  const log::SymbolId frames[] = {w.symbol("Robot"), w.symbol("Cup1"), w.symbol("Bowl1"), w.symbol("Spoon1")};
  const log::SymbolId routines[] = {w.symbol("navigate"), w.symbol("grasp"), w.symbol("perceive")};
  const log::SymbolId gripper = w.symbol("gripper-opening");
  const char* objects[] = {"Cup1", "Bowl1", "Spoon1"};
  const char* places[] = {"Table", "Counter", "Fridge"};
  const log::TaskId top = w.new_task_id();
  w.task_begin(top, log::kNoTask, w.symbol("set-table"),
               w.term(Term::compound("Achieve", {Term::atom("TableSet")})), 0);
  std::uint64_t written = 1;
  TimeNs t = 0;
  for (std::uint64_t tick = 0; written < events; ++tick) {
    t = static_cast<TimeNs>(tick) * 10'000'000;  // 100 Hz
    for (int f = 0; f < 4; ++f) {
      const double s = static_cast<double>(tick) * 0.001;
      w.pose(frames[f], t + f, Eigen::Vector3d(s + f, 0.5 * f, 0.8),
             Eigen::Quaterniond(std::cos(s), 0, 0, std::sin(s)));
    }
    written += 4;
    if (tick % 10 == 0) {
      const int k = static_cast<int>(tick / 10);
      const char* obj = objects[k % 3];
      const char* place = places[k % 3];
      const log::TaskId task = w.new_task_id();
      const log::TermId goal = w.term(
          Term::compound("Achieve", {Term::compound("Loc", {Term::atom("Robot"), Term::atom(place)})}));
      w.task_begin(task, top, routines[k % 3], goal, t + 5);
      w.task_status(task, log::TaskStatus::kActive, t + 6);
      w.task_end(task, k % 7 == 0 ? log::TaskStatus::kFailed : log::TaskStatus::kDone, log::kNoTerm,
                 t + 9'000'000);
      w.event(w.term(Term::compound("LocChange", {Term::atom("Robot")})), t + 7);
      w.fluent(gripper, w.real(static_cast<double>(k % 5) * 0.02), t + 8);
      const log::TermId occasion = w.term(Term::compound("ObjectVisible", {Term::atom(obj)}));
      if (k % 2 == 0) {
        w.occasion_begin(occasion, t + 9);
      } else {
        w.occasion_end(w.term(Term::compound("ObjectVisible", {Term::atom(objects[(k - 1) % 3])})), t + 9);
      }
      written += 6;
      if (k % 5 == 0) {
        const log::DesignatorId d = w.new_designator_id();
        const log::TermId props[] = {w.term(Term::compound("Type", {Term::atom("Cup")})),
                                     w.term(Term::compound("Color", {Term::atom(k % 2 ? "Green" : "Red")}))};
        w.designator_create(d, log::DesignatorType::kObject, props, t + 10);
        w.designator_resolve(d, w.atom(obj), t + 11);
        written += 2;
      }
    }
  }
  w.task_end(top, log::TaskStatus::kDone, log::kNoTerm, t + 1);
  ++written;
  check(w.close());
  return written;
}

// --- the floor: rows materialized in memory, then a minimal prepared-statement loop -------------------
struct Blob {
  std::string bytes;
};
using Value = std::variant<std::monostate, std::int64_t, double, std::string, Blob>;
struct TableRows {
  std::string insert_sql;
  int columns = 0;
  std::vector<Value> values;  // row-major
};
struct PoseRow {
  std::int64_t episode, frame, t, t_end;
  double v[7];
};
struct EpisodeRows {
  std::vector<TableRows> tables;
  std::vector<PoseRow> poses;  // the bulk, kept typed so that the floor loop is as tight as it gets
  TableRows pose_blocks;       // the same samples as the import stored them
};

// The pose samples one row each, as a plain table (the floor's "rows" storage).
constexpr const char* kPoseRowsTable =
    "CREATE TABLE pose_rows (pose INTEGER PRIMARY KEY, episode INTEGER NOT NULL, frame INTEGER NOT NULL, "
    "t INTEGER NOT NULL, t_end INTEGER NOT NULL, x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL, "
    "qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL); "
    "CREATE INDEX pose_rows_by_frame_time ON pose_rows (episode, frame, t)";

TableRows load(sqlite3* db, const std::string& table, const std::string& where) {
  TableRows rows;
  sqlite3_stmt* stmt = nullptr;
  const std::string sql = "SELECT * FROM " + table + " " + where;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) die(sqlite3_errmsg(db));
  rows.columns = sqlite3_column_count(stmt);
  rows.insert_sql = "INSERT INTO " + table + " VALUES (";
  for (int i = 0; i < rows.columns; ++i) rows.insert_sql += i ? ", ?" : "?";
  rows.insert_sql += ")";
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    for (int i = 0; i < rows.columns; ++i) {
      switch (sqlite3_column_type(stmt, i)) {
        case SQLITE_INTEGER:
          rows.values.emplace_back(static_cast<std::int64_t>(sqlite3_column_int64(stmt, i)));
          break;
        case SQLITE_FLOAT:
          rows.values.emplace_back(sqlite3_column_double(stmt, i));
          break;
        case SQLITE_NULL:
          rows.values.emplace_back(std::monostate{});
          break;
        case SQLITE_BLOB:
          rows.values.emplace_back(
              Blob{std::string(reinterpret_cast<const char*>(sqlite3_column_blob(stmt, i)),
                               static_cast<std::size_t>(sqlite3_column_bytes(stmt, i)))});
          break;
        default:
          rows.values.emplace_back(std::string(reinterpret_cast<const char*>(sqlite3_column_text(stmt, i)),
                                               static_cast<std::size_t>(sqlite3_column_bytes(stmt, i))));
      }
    }
  }
  sqlite3_finalize(stmt);
  return rows;
}

EpisodeRows load_episode(sqlite3* db, std::int64_t episode, bool with_terms) {
  EpisodeRows rows;
  const std::string e = std::to_string(episode);
  const std::string tasks = "(SELECT task FROM tasks WHERE episode = " + e + ")";
  const std::string desigs = "(SELECT designator FROM designators WHERE episode = " + e + ")";
  const std::string fails = "(SELECT failure FROM failures WHERE episode = " + e + ")";
  if (with_terms) {
    for (const char* t : {"terms", "term_args", "term_poses"}) rows.tables.push_back(load(db, t, ""));
  }
  for (const char* t :
       {"episodes", "tasks", "failures", "fluents", "designators", "occasions", "events", "annotations"}) {
    rows.tables.push_back(load(db, t, "WHERE episode = " + e));
  }
  rows.tables.push_back(load(db, "task_closure", "WHERE descendant IN " + tasks));
  rows.tables.push_back(load(db, "task_status", "WHERE task IN " + tasks));
  rows.tables.push_back(load(db, "failure_attributes", "WHERE failure IN " + fails));
  for (const char* t : {"designator_properties", "designator_equates", "designator_newest",
                        "designator_chain", "designator_values"}) {
    rows.tables.push_back(load(db, t, "WHERE designator IN " + desigs));
  }
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db,
                     ("SELECT episode, frame, t, t_end, x, y, z, qw, qx, qy, qz FROM poses WHERE episode = " +
                      e + " ORDER BY pose")
                         .c_str(),
                     -1, &stmt, nullptr);
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    PoseRow p{sqlite3_column_int64(stmt, 0),
              sqlite3_column_int64(stmt, 1),
              sqlite3_column_int64(stmt, 2),
              sqlite3_column_int64(stmt, 3),
              {}};
    for (int i = 0; i < 7; ++i) p.v[i] = sqlite3_column_double(stmt, 4 + i);
    rows.poses.push_back(p);
  }
  sqlite3_finalize(stmt);
  rows.pose_blocks = load(db, "pose_blocks", "WHERE episode = " + e);
  return rows;
}

void exec(sqlite3* db, const std::string& sql) {
  char* error = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) die(error ? error : sql);
}

void insert_rows(sqlite3* db, const TableRows& table) {
  if (table.values.empty()) return;
  {  // one prepared statement per table
    sqlite3_stmt* stmt = nullptr;
    sqlite3_prepare_v2(db, table.insert_sql.c_str(), -1, &stmt, nullptr);
    for (std::size_t r = 0; r < table.values.size(); r += static_cast<std::size_t>(table.columns)) {
      for (int c = 0; c < table.columns; ++c) {
        const Value& v = table.values[r + static_cast<std::size_t>(c)];
        if (const auto* i = std::get_if<std::int64_t>(&v)) {
          sqlite3_bind_int64(stmt, c + 1, *i);
        } else if (const auto* d = std::get_if<double>(&v)) {
          sqlite3_bind_double(stmt, c + 1, *d);
        } else if (const auto* s = std::get_if<std::string>(&v)) {
          sqlite3_bind_text(stmt, c + 1, s->data(), static_cast<int>(s->size()), SQLITE_STATIC);
        } else if (const auto* b = std::get_if<Blob>(&v)) {
          sqlite3_bind_blob(stmt, c + 1, b->bytes.data(), static_cast<int>(b->bytes.size()), SQLITE_STATIC);
        } else {
          sqlite3_bind_null(stmt, c + 1);
        }
      }
      if (sqlite3_step(stmt) != SQLITE_DONE) die(sqlite3_errmsg(db));
      sqlite3_reset(stmt);
    }
    sqlite3_finalize(stmt);
  }
}

// Inserts one episode's rows with plain prepared statements in one transaction; the pose samples one
// row each into pose_rows, or as the import's pose_blocks rows.
void floor_insert(sqlite3* db, const EpisodeRows& rows, bool sample_rows) {
  exec(db, "BEGIN IMMEDIATE");
  for (const TableRows& table : rows.tables) insert_rows(db, table);
  if (!sample_rows) {
    insert_rows(db, rows.pose_blocks);
    exec(db, "COMMIT");
    return;
  }
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db,
                     "INSERT INTO pose_rows (episode, frame, t, t_end, x, y, z, qw, qx, qy, qz) "
                     "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                     -1, &stmt, nullptr);
  for (const PoseRow& p : rows.poses) {
    sqlite3_bind_int64(stmt, 1, p.episode);
    sqlite3_bind_int64(stmt, 2, p.frame);
    sqlite3_bind_int64(stmt, 3, p.t);
    sqlite3_bind_int64(stmt, 4, p.t_end);
    for (int i = 0; i < 7; ++i) sqlite3_bind_double(stmt, 5 + i, p.v[i]);
    if (sqlite3_step(stmt) != SQLITE_DONE) die(sqlite3_errmsg(db));
    sqlite3_reset(stmt);
  }
  sqlite3_finalize(stmt);
  exec(db, "COMMIT");
}

std::unique_ptr<store::Database> fresh_db(const std::string& path) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix, ec);
  auto db = store::Database::open(path, store::OpenMode::kCreate);
  if (!db) die(db.status().to_string());
  return std::move(db).value();
}

std::uint64_t db_bytes(store::Database& db) {
  exec(db.handle(), "PRAGMA wal_checkpoint(TRUNCATE)");
  std::error_code ec;
  std::uint64_t bytes = std::filesystem::file_size(db.path(), ec);
  const std::uint64_t wal = std::filesystem::file_size(db.path() + "-wal", ec);
  return bytes + (ec ? 0 : wal);
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t total_events = 10'000'000;
  int episodes = 10;
  int runs = 3;
  bool import_only = false;
  std::string dir = (std::filesystem::temp_directory_path() / "cramq-import-bench").string();
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string arg = argv[i];
    if (arg == "--events")
      total_events = std::stoull(argv[i + 1]);
    else if (arg == "--episodes")
      episodes = std::stoi(argv[i + 1]);
    else if (arg == "--runs")
      runs = std::stoi(argv[i + 1]);
    else if (arg == "--import-only")  // for profiling: generate and import once, print nothing else
      import_only = argv[i + 1] == std::string("1");
    else if (arg == "--dir")
      dir = argv[i + 1];
    else
      die("unknown option " + arg + " (--events N --episodes K --runs R --dir DIR)");
  }
  std::filesystem::create_directories(dir);

  std::vector<std::string> logs;
  std::uint64_t events = 0, log_bytes = 0;
  auto start = Clock::now();
  for (int e = 0; e < episodes; ++e) {
    logs.push_back(dir + "/episode-" + std::to_string(e) + ".cramlog");
    events += write_episode(logs.back(), e, total_events / static_cast<std::uint64_t>(episodes));
    log_bytes += std::filesystem::file_size(logs.back());
  }
  std::fprintf(stderr, "generated %d logs, %llu events, %.1f MB, in %.1fs\n", episodes,
               static_cast<unsigned long long>(events), log_bytes / 1e6, seconds_since(start));

  if (import_only) {
    auto db = fresh_db(dir + "/bench.db");
    const double c = cpu_now();
    for (const std::string& path : logs) {
      if (!store::import_log(*db, path)) die("import failed");
    }
    std::printf("import: %.2f CPU s\n", cpu_now() - c);
    return 0;
  }
  // Read only.
  std::vector<double> read_times, read_cpu;
  std::uint64_t read_events = 0;
  double cpu = 0;
  for (int r = 0; r < runs; ++r) {
    start = Clock::now();
    cpu = cpu_now();
    read_events = 0;
    for (const std::string& path : logs) {
      auto reader = log::Reader::open(path);
      if (!reader) die(reader.status().to_string());
      log::Record record;
      while (*(*reader)->next(record)) {
      }
      read_events += (*reader)->stats().events;
    }
    read_times.push_back(seconds_since(start));
    read_cpu.push_back(cpu_now() - cpu);
  }

  // cramq import.
  const std::string db_path = dir + "/bench.db";
  std::vector<double> import_times, import_cpu;
  std::uint64_t bytes = 0;
  for (int r = 0; r < runs; ++r) {
    auto db = fresh_db(db_path);
    start = Clock::now();
    cpu = cpu_now();
    std::uint64_t imported = 0;
    for (const std::string& path : logs) {
      auto outcome = store::import_log(*db, path);
      if (!outcome) die(outcome.status().to_string());
      imported += outcome->events;
    }
    import_times.push_back(seconds_since(start));
    import_cpu.push_back(cpu_now() - cpu);
    if (imported != events)
      die("imported " + std::to_string(imported) + " events, expected " + std::to_string(events));
    bytes = db_bytes(*db);
  }

  // The floor's rows: exactly what the import stored.
  std::vector<EpisodeRows> rows;
  std::uint64_t row_count = 0;
  {
    auto db = store::Database::open(db_path, store::OpenMode::kReadOnly);
    if (!db) die(db.status().to_string());
    for (int e = 1; e <= episodes; ++e) {
      rows.push_back(load_episode((*db)->handle(), e, e == 1));
      row_count += rows.back().poses.size();
      for (const TableRows& t : rows.back().tables)
        row_count += t.values.size() / static_cast<std::size_t>(t.columns);
    }
  }
  std::vector<double> floor_times, blocks_times, floor_cpu, blocks_cpu;
  std::uint64_t floor_bytes = 0;
  const std::string floor_path = dir + "/floor.db";
  for (int r = 0; r < runs; ++r) {
    {
      auto db = fresh_db(floor_path);
      exec(db->handle(), "DROP TABLE pose_blocks");
      exec(db->handle(), kPoseRowsTable);
      start = Clock::now();
      cpu = cpu_now();
      for (const EpisodeRows& episode : rows) floor_insert(db->handle(), episode, true);
      floor_times.push_back(seconds_since(start));
      floor_cpu.push_back(cpu_now() - cpu);
      floor_bytes = db_bytes(*db);
    }
    {
      auto db = fresh_db(floor_path);
      start = Clock::now();
      cpu = cpu_now();
      for (const EpisodeRows& episode : rows) floor_insert(db->handle(), episode, false);
      blocks_times.push_back(seconds_since(start));
      blocks_cpu.push_back(cpu_now() - cpu);
    }
  }
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(floor_path + suffix, ec);

  const double t_read = median(read_times), t_import = median(import_times), t_floor = median(floor_times),
               t_blocks = median(blocks_times);
  const double ev = static_cast<double>(events);
  std::printf("cramq import benchmark: %d episodes, %llu events (%.0f%% poses), %.1f MB of logs, %llu rows; "
              "median of %d runs\n\n",
              episodes, static_cast<unsigned long long>(events),
              100.0 * static_cast<double>(rows.empty() ? 0 : [&] {
                std::uint64_t p = 0;
                for (const EpisodeRows& e : rows) p += e.poses.size();
                return p;
              }()) / ev,
              log_bytes / 1e6, static_cast<unsigned long long>(row_count), runs);
  std::printf("| %-54s | %7s | %12s | %8s | %7s | %12s | %8s |\n", "run", "wall s", "events/s", "vs rows",
              "CPU s", "events/CPU-s", "vs rows");
  std::printf("|%s|%s|%s|%s|%s|%s|%s|\n", std::string(56, '-').c_str(), std::string(9, '-').c_str(),
              std::string(14, '-').c_str(), std::string(10, '-').c_str(), std::string(9, '-').c_str(),
              std::string(14, '-').c_str(), std::string(10, '-').c_str());
  const double c_floor = median(floor_cpu);
  auto line = [&](const char* name, double t, double c) {
    std::printf("| %-54s | %7.2f | %12.0f | %7.2fx | %7.2f | %12.0f | %7.2fx |\n", name, t, ev / t,
                t / t_floor, c, ev / c, c / c_floor);
  };
  line("read only (Reader::next, no SQLite)", t_read, median(read_cpu));
  line("cramq import (Reader + importer, all indexes)", t_import, median(import_cpu));
  line("floor, rows: prepared INSERTs, a row per pose sample", t_floor, c_floor);
  line("floor, blocks: prepared INSERTs of the stored rows", t_blocks, median(blocks_cpu));
  std::printf(
      "\ndatabase: %.1f MB, %.1f bytes/event (log: %.1f bytes/event; a row per pose sample: %.1f MB)\n",
      bytes / 1e6, static_cast<double>(bytes) / ev, static_cast<double>(log_bytes) / ev, floor_bytes / 1e6);
  (void)read_events;
  return 0;
}
