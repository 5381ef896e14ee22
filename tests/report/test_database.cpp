#include "test_database.h"
#include "cramq/store/database.h"

#include <cctype>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "cramq/core/term_key.h"

namespace cramq::report::testing {
namespace {

class Parser {
 public:
  explicit Parser(std::string_view s) : s_(s) {}
  Term parse() {
    skip();
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_' ||
                                s_[pos_] == '-' || s_[pos_] == '#')) {
      ++pos_;
    }
    std::string word(s_.substr(start, pos_ - start));
    if (word.empty()) throw std::runtime_error("bad term: " + std::string(s_));
    skip();
    if (pos_ < s_.size() && s_[pos_] == '(') {
      ++pos_;
      std::vector<Term> args;
      for (;;) {
        args.push_back(parse());
        skip();
        if (pos_ < s_.size() && s_[pos_] == ',') {
          ++pos_;
          continue;
        }
        if (pos_ < s_.size() && s_[pos_] == ')') {
          ++pos_;
          break;
        }
        throw std::runtime_error("bad term: " + std::string(s_));
      }
      return Term::compound(word, std::move(args));
    }
    if (std::isdigit(static_cast<unsigned char>(word[0])) || word[0] == '-')
      return Term::integer(std::stoll(word));
    return Term::atom(word);
  }

 private:
  void skip() {
    while (pos_ < s_.size() && s_[pos_] == ' ') ++pos_;
  }
  std::string_view s_;
  std::size_t pos_ = 0;
};

std::string read_schema() {
  std::ifstream in(std::string(CRAMQ_SOURCE_DIR) + "/src/store/schema.sql");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

Term parse_term(std::string_view text) {
  return Parser(text).parse();
}

TestDatabase::TestDatabase(const std::string& path) {
  if (path != ":memory:") std::remove(path.c_str());
  if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) throw std::runtime_error("cannot open " + path);
  // Fixture files need no durability; without this every row would be an fsync'ed transaction.
  exec("PRAGMA synchronous = OFF; PRAGMA journal_mode = MEMORY");
  exec(read_schema());
  exec("PRAGMA user_version = " + std::to_string(cramq::store::kSchemaVersion));
}

TestDatabase::~TestDatabase() {
  sqlite3_close(db_);
}

void TestDatabase::exec(const std::string& sql) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    std::string message = error ? error : "?";
    sqlite3_free(error);
    throw std::runtime_error("sql: " + message + " in: " + sql.substr(0, 200));
  }
}

namespace {
std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}
std::string null_or(std::int64_t v) {
  return v == 0 ? "NULL" : std::to_string(v);
}
}  // namespace

namespace {
std::string blob_literal(const std::string& bytes) {
  static const char* hex = "0123456789ABCDEF";
  std::string out = "X'";
  for (unsigned char c : bytes) {
    out += hex[c >> 4];
    out += hex[c & 15];
  }
  return out + "'";
}
}  // namespace

std::int64_t TestDatabase::intern(const Term& t) {
  const std::string text = t.to_string();
  std::vector<std::int64_t> args;
  for (const Term& a : t.args()) args.push_back(intern(a));
  // The importer's hash-cons key (docs/schema.md), so that the query engine finds these terms.
  const std::string key = t.kind() == TermKind::kInteger    ? integer_key(t.int_value())
                          : t.kind() == TermKind::kCompound ? compound_key(t.name(), args)
                                                            : atom_key(t.kind(), t.name());
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db_, "SELECT term FROM terms WHERE key = ?", -1, &stmt, nullptr);
  sqlite3_bind_blob(stmt, 1, key.data(), static_cast<int>(key.size()), SQLITE_TRANSIENT);
  std::int64_t id = 0;
  if (sqlite3_step(stmt) == SQLITE_ROW) id = sqlite3_column_int64(stmt, 0);
  sqlite3_finalize(stmt);
  if (id != 0) return id;
  const int kind = static_cast<int>(t.kind());
  std::string ival = t.kind() == TermKind::kInteger ? std::to_string(t.int_value()) : "NULL";
  exec("INSERT INTO terms (kind, functor, arity, ival, fval, text, key) VALUES (" + std::to_string(kind) +
       ", " + (t.kind() == TermKind::kInteger ? std::string("NULL") : quote(t.name())) + ", " +
       std::to_string(t.arity()) + ", " + ival + ", " + ival + ", " + quote(text) + ", " + blob_literal(key) +
       ")");
  id = sqlite3_last_insert_rowid(db_);
  for (std::size_t i = 0; i < args.size(); ++i) {
    exec("INSERT INTO term_args VALUES (" + std::to_string(id) + ", " + std::to_string(i) + ", " +
         std::to_string(args[i]) + ")");
  }
  return id;
}

std::int64_t TestDatabase::term(std::string_view text) {
  return intern(parse_term(text));
}

std::int64_t TestDatabase::episode(const std::string& name, TimeNs duration, const std::string& uuid) {
  static int counter = 0;
  const std::string id =
      uuid.empty() ? "00000000-0000-4000-8000-" + std::to_string(100000000000 + ++counter) : uuid;
  exec(
      "INSERT INTO episodes (uuid, name, scenario, wall_start_ns, duration_ns, integrity, imported_at) "
      "VALUES (" +
      quote(id) + ", " + quote(name) + ", 'test', " + std::to_string(counter) + ", " +
      std::to_string(duration) + ", 'complete', '2026-01-01T00:00:00Z')");
  return sqlite3_last_insert_rowid(db_);
}

std::int64_t TestDatabase::task(std::int64_t episode, std::int64_t parent, const std::string& name,
                                const std::string& goal, TimeNs t_start, TimeNs t_end,
                                const std::string& outcome) {
  const std::int64_t name_id = term(name);
  const std::int64_t goal_id = goal.empty() ? 0 : term(goal);
  const std::int64_t outcome_id = outcome.empty() ? 0 : term(outcome);
  exec("INSERT INTO tasks (episode, log_id, parent, name, goal, t_start, t_end, outcome) VALUES (" +
       std::to_string(episode) + ", " + std::to_string(next_log_id_++) + ", " + null_or(parent) + ", " +
       std::to_string(name_id) + ", " + null_or(goal_id) + ", " + std::to_string(t_start) + ", " +
       (t_end == kOpenEnd ? std::string("NULL") : std::to_string(t_end)) + ", " + null_or(outcome_id) + ")");
  const std::int64_t id = sqlite3_last_insert_rowid(db_);
  if (parent != 0) {
    exec("INSERT INTO task_closure SELECT ancestor, " + std::to_string(id) +
         ", depth + 1 FROM task_closure " + "WHERE descendant = " + std::to_string(parent));
    exec("INSERT INTO task_closure VALUES (" + std::to_string(parent) + ", " + std::to_string(id) + ", 1)");
  }
  return id;
}

std::int64_t TestDatabase::failure(std::int64_t episode, std::int64_t task, const std::string& cls,
                                   TimeNs t) {
  exec("INSERT INTO failures (episode, log_id, task, class, t) VALUES (" + std::to_string(episode) + ", " +
       std::to_string(next_log_id_++) + ", " + std::to_string(task) + ", " + std::to_string(term(cls)) +
       ", " + std::to_string(t) + ")");
  return sqlite3_last_insert_rowid(db_);
}

void TestDatabase::occasion(std::int64_t episode, const std::string& text, TimeNs t_begin, TimeNs t_end) {
  exec("INSERT INTO occasions VALUES (" + std::to_string(episode) + ", " + std::to_string(term(text)) + ", " +
       std::to_string(t_begin) + ", " + std::to_string(t_end) + ")");
}

void TestDatabase::pose(std::int64_t episode, const std::string& frame, TimeNs t, double x, double y) {
  exec("INSERT INTO poses (episode, frame, t, t_end, x, y, z, qw, qx, qy, qz) VALUES (" +
       std::to_string(episode) + ", " + std::to_string(term(frame)) + ", " + std::to_string(t) + ", " +
       std::to_string(kOpenEnd) + ", " + std::to_string(x) + ", " + std::to_string(y) + ", 0, 1, 0, 0, 0)");
}

}  // namespace cramq::report::testing
