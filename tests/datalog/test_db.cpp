#include "test_db.h"

#include <gtest/gtest.h>

#include "cramq/core/term_key.h"
#include "cramq/store/database.h"

#include <fstream>
#include <sstream>

namespace cramq::datalog::testing {

TestDb::TestDb(const std::string& name) {
  namespace fs = std::filesystem;
  fs::path dir = fs::path(CRAMQ_BINARY_DIR) / "datalog-test-dbs";
  fs::create_directories(dir);
  path_ = (dir / (name + ".db")).string();
  fs::remove(path_);
  if (sqlite3_open(path_.c_str(), &db_) != SQLITE_OK) ADD_FAILURE() << "cannot create " << path_;
  exec("PRAGMA journal_mode = MEMORY; PRAGMA synchronous = OFF");
  std::ifstream in(std::string(CRAMQ_SOURCE_DIR) + "/src/store/schema.sql");
  std::stringstream ss;
  ss << in.rdbuf();
  exec(ss.str());
  exec("PRAGMA user_version = " + std::to_string(cramq::store::kSchemaVersion));
  exec("BEGIN");
}

TestDb::~TestDb() {
  sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr);
  sqlite3_close(db_);
}

void TestDb::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    ADD_FAILURE() << "SQL failed: " << (err ? err : "?") << "\n" << sql.substr(0, 300);
  }
  sqlite3_free(err);
}

std::int64_t TestDb::add_term(int kind, const std::string& functor, const std::vector<std::int64_t>& args,
                              std::int64_t ival, double fval, const std::string& text,
                              const std::string& key) {
  auto it = keys_.find(key);
  if (it != keys_.end()) return it->second;
  std::int64_t id = static_cast<std::int64_t>(keys_.size()) + 1;
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(
      db_, "INSERT INTO terms (term, kind, functor, arity, ival, fval, text, key) VALUES (?,?,?,?,?,?,?,?)",
      -1, &st, nullptr);
  sqlite3_bind_int64(st, 1, id);
  sqlite3_bind_int(st, 2, kind);
  if (functor.empty() && (kind == 2 || kind == 3))
    sqlite3_bind_null(st, 3);
  else
    sqlite3_bind_text(st, 3, functor.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int64(st, 4, static_cast<std::int64_t>(args.size()));
  if (kind == 2 || kind == 6)
    sqlite3_bind_int64(st, 5, ival);
  else
    sqlite3_bind_null(st, 5);
  if (kind == 2 || kind == 3)
    sqlite3_bind_double(st, 6, fval);
  else
    sqlite3_bind_null(st, 6);
  sqlite3_bind_text(st, 7, text.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_blob(st, 8, key.data(), static_cast<int>(key.size()), SQLITE_TRANSIENT);
  if (sqlite3_step(st) != SQLITE_DONE) ADD_FAILURE() << "insert term " << text << ": " << sqlite3_errmsg(db_);
  sqlite3_finalize(st);
  for (std::size_t i = 0; i < args.size(); ++i) {
    exec("INSERT INTO term_args VALUES (" + std::to_string(id) + ", " + std::to_string(i) + ", " +
         std::to_string(args[i]) + ")");
  }
  keys_[key] = id;
  text_[id] = text;
  return id;
}

std::int64_t TestDb::atom(const std::string& name) {
  return add_term(1, name, {}, 0, 0, name, atom_key(TermKind::kAtom, name));
}

std::int64_t TestDb::integer(std::int64_t v) {
  return add_term(2, "", {}, v, static_cast<double>(v), std::to_string(v), integer_key(v));
}

std::int64_t TestDb::compound(const std::string& functor, const std::vector<std::int64_t>& args) {
  std::string text = functor + "(";
  for (std::size_t i = 0; i < args.size(); ++i) text += (i ? ", " : "") + text_.at(args[i]);
  return add_term(5, functor, args, 0, 0, text + ")", compound_key(functor, args));
}

std::int64_t TestDb::episode(const std::string& name) {
  exec("INSERT INTO episodes (uuid, name, wall_start_ns, duration_ns, integrity, imported_at) VALUES ('" +
       name + "-uuid', '" + name + "', 0, 0, 'complete', 'now')");
  return sqlite3_last_insert_rowid(db_);
}

std::int64_t TestDb::task(std::int64_t episode, std::int64_t parent, const std::string& name,
                          std::int64_t goal, std::int64_t t_start, std::int64_t t_end,
                          const std::string& outcome) {
  std::int64_t name_id = atom(name);
  std::string outcome_sql = outcome.empty() ? "NULL" : std::to_string(atom(outcome));
  exec("INSERT INTO tasks (episode, log_id, parent, name, goal, t_start, t_end, outcome) VALUES (" +
       std::to_string(episode) + ", " + std::to_string(next_log_id_++) + ", " +
       (parent ? std::to_string(parent) : "NULL") + ", " + std::to_string(name_id) + ", " +
       (goal ? std::to_string(goal) : "NULL") + ", " + std::to_string(t_start) + ", " +
       (t_end < 0 ? "NULL" : std::to_string(t_end)) + ", " + outcome_sql + ")");
  std::int64_t id = sqlite3_last_insert_rowid(db_);
  parent_[id] = parent;
  int depth = 1;
  for (std::int64_t a = parent; a; a = parent_[a], ++depth) {
    exec("INSERT INTO task_closure VALUES (" + std::to_string(a) + ", " + std::to_string(id) + ", " +
         std::to_string(depth) + ")");
  }
  // Status intervals: Created at start (1 ns), Active until the end, then the outcome.
  std::int64_t active = atom("Active");
  std::int64_t end = t_end < 0 ? kOpen : t_end;
  exec("INSERT INTO task_status VALUES (" + std::to_string(id) + ", " + std::to_string(active) + ", " +
       std::to_string(t_start) + ", " + std::to_string(end) + ")");
  if (t_end >= 0 && !outcome.empty()) {
    exec("INSERT INTO task_status VALUES (" + std::to_string(id) + ", " + outcome_sql + ", " +
         std::to_string(t_end) + ", " + std::to_string(kOpen) + ")");
  }
  return id;
}

std::int64_t TestDb::failure(std::int64_t episode, std::int64_t task, const std::string& cls,
                             std::int64_t t) {
  exec("INSERT INTO failures (episode, log_id, task, class, t) VALUES (" + std::to_string(episode) + ", " +
       std::to_string(next_log_id_++) + ", " + std::to_string(task) + ", " + std::to_string(atom(cls)) +
       ", " + std::to_string(t) + ")");
  return sqlite3_last_insert_rowid(db_);
}

void TestDb::occasion(std::int64_t episode, std::int64_t term, std::int64_t t_begin, std::int64_t t_end) {
  exec("INSERT INTO occasions VALUES (" + std::to_string(episode) + ", " + std::to_string(term) + ", " +
       std::to_string(t_begin) + ", " + std::to_string(t_end) + ")");
}

void TestDb::event(std::int64_t episode, std::int64_t term, std::int64_t t) {
  exec("INSERT INTO events VALUES (" + std::to_string(episode) + ", " + std::to_string(term) + ", " +
       std::to_string(t) + ")");
}

void TestDb::pose_stream(std::int64_t episode, const std::string& frame,
                         const std::vector<std::pair<std::int64_t, std::vector<double>>>& samples) {
  std::int64_t f = atom(frame);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    std::int64_t end = i + 1 < samples.size() ? samples[i + 1].first : kOpen;
    const std::vector<double>& v = samples[i].second;
    std::ostringstream sql;
    sql << "INSERT INTO poses (episode, frame, t, t_end, x, y, z, qw, qx, qy, qz) VALUES (" << episode << ", "
        << f << ", " << samples[i].first << ", " << end;
    for (double d : v) sql << ", " << d;
    sql << ")";
    exec(sql.str());
  }
}

std::int64_t TestDb::designator(std::int64_t episode, std::int64_t t_created) {
  ++designators_;
  std::int64_t id = add_term(6, "", {}, episode, 0, "Desig#" + std::to_string(designators_),
                             designator_key(episode, static_cast<std::uint64_t>(designators_)));
  exec("INSERT INTO designators VALUES (" + std::to_string(id) + ", " + std::to_string(episode) + ", " +
       std::to_string(designators_) + ", 'object', " + std::to_string(t_created) + ")");
  return id;
}

}  // namespace cramq::datalog::testing
