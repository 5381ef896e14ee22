#include "common/fixture_db.h"

#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cramq/core/term_key.h"
#include "cramq/store/database.h"
#include "cramq/store/pose_samples.h"

namespace cramq::testing {
namespace {

namespace fs = std::filesystem;

class TermParser {
 public:
  explicit TermParser(std::string_view s) : s_(s) {}
  Term parse() {
    skip();
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_' ||
                                s_[pos_] == '-' || s_[pos_] == '#')) {
      ++pos_;
    }
    const std::string word(s_.substr(start, pos_ - start));
    if (word.empty()) return fail();
    skip();
    if (pos_ < s_.size() && s_[pos_] == '(') {
      ++pos_;
      std::vector<Term> args;
      for (;;) {
        args.push_back(parse());
        skip();
        if (pos_ < s_.size() && s_[pos_] == ',') {
          ++pos_;
        } else if (pos_ < s_.size() && s_[pos_] == ')') {
          ++pos_;
          break;
        } else {
          return fail();
        }
      }
      return Term::compound(word, std::move(args));
    }
    if (std::isdigit(static_cast<unsigned char>(word[0])) || word[0] == '-')
      return Term::integer(std::stoll(word));
    return Term::atom(word);
  }

 private:
  Term fail() {
    ADD_FAILURE() << "fixture term is not an atom, integer or compound: " << s_;
    pos_ = s_.size();
    return Term::atom("?");
  }
  void skip() {
    while (pos_ < s_.size() && s_[pos_] == ' ') ++pos_;
  }
  std::string_view s_;
  std::size_t pos_ = 0;
};

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string null_or(std::int64_t v) {
  return v == 0 ? "NULL" : std::to_string(v);
}

}  // namespace

Term parse_term(std::string_view text) {
  return TermParser(text).parse();
}

std::string fixture_db_path(const std::string& name) {
  return (fs::path(CRAMQ_BINARY_DIR) / "test-dbs" / (name + ".db")).string();
}

FixtureDb::FixtureDb(const std::string& path) : path_(path) {
  if (path != ":memory:") {
    std::error_code ec;
    fs::remove(path, ec);
    if (fs::path(path).has_parent_path()) fs::create_directories(fs::path(path).parent_path(), ec);
  }
  if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) ADD_FAILURE() << "cannot create " << path;
  if (!store::attach_pose_samples(db_)) ADD_FAILURE() << "cannot attach the poses table";
  // Fixture files need no durability; the rows go in as one transaction (see the class comment).
  exec("PRAGMA journal_mode = MEMORY; PRAGMA synchronous = OFF");
  std::ifstream in(std::string(CRAMQ_SOURCE_DIR) + "/src/store/schema.sql");
  std::stringstream schema;
  schema << in.rdbuf();
  exec(schema.str());
  exec("PRAGMA user_version = " + std::to_string(store::kSchemaVersion));
  exec("BEGIN");
}

FixtureDb::~FixtureDb() {
  database_.reset();
  sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr);
  sqlite3_close(db_);
}

store::Database& FixtureDb::database() {
  if (!database_) database_ = store::Database::borrow(db_, path_);
  return *database_;
}

void FixtureDb::exec(const std::string& sql) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    ADD_FAILURE() << "fixture SQL failed: " << (error ? error : "?") << "\n" << sql.substr(0, 300);
  }
  sqlite3_free(error);
}

void FixtureDb::commit() {
  exec("COMMIT");
  exec("BEGIN");
}

std::int64_t FixtureDb::add_term(TermKind kind, const std::string& functor,
                                 const std::vector<std::int64_t>& args, std::int64_t ival,
                                 const std::string& text, const std::string& key) {
  const auto it = keys_.find(key);
  if (it != keys_.end()) return it->second;
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db_,
                     "INSERT INTO terms (kind, functor, arity, ival, fval, text, key) VALUES (?,?,?,?,?,?,?)",
                     -1, &st, nullptr);
  const bool number = kind == TermKind::kInteger || kind == TermKind::kFloat;
  sqlite3_bind_int(st, 1, static_cast<int>(kind));
  if (functor.empty() && number) {
    sqlite3_bind_null(st, 2);
  } else {
    sqlite3_bind_text(st, 2, functor.c_str(), -1, SQLITE_TRANSIENT);
  }
  sqlite3_bind_int64(st, 3, static_cast<std::int64_t>(args.size()));
  if (kind == TermKind::kInteger || kind == TermKind::kDesignator) {
    sqlite3_bind_int64(st, 4, ival);
  } else {
    sqlite3_bind_null(st, 4);
  }
  if (number) {
    sqlite3_bind_double(st, 5, static_cast<double>(ival));
  } else {
    sqlite3_bind_null(st, 5);
  }
  sqlite3_bind_text(st, 6, text.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_blob(st, 7, key.data(), static_cast<int>(key.size()), SQLITE_TRANSIENT);
  if (sqlite3_step(st) != SQLITE_DONE) ADD_FAILURE() << "insert term " << text << ": " << sqlite3_errmsg(db_);
  sqlite3_finalize(st);
  const std::int64_t id = sqlite3_last_insert_rowid(db_);
  for (std::size_t i = 0; i < args.size(); ++i) {
    exec("INSERT INTO term_args VALUES (" + std::to_string(id) + ", " + std::to_string(i) + ", " +
         std::to_string(args[i]) + ")");
  }
  keys_[key] = id;
  text_[id] = text;
  return id;
}

std::int64_t FixtureDb::atom(const std::string& name) {
  return add_term(TermKind::kAtom, name, {}, 0, name, atom_key(TermKind::kAtom, name));
}

std::int64_t FixtureDb::integer(std::int64_t value) {
  return add_term(TermKind::kInteger, "", {}, value, std::to_string(value), integer_key(value));
}

std::int64_t FixtureDb::compound(const std::string& functor, const std::vector<std::int64_t>& args) {
  std::string text = functor + "(";
  for (std::size_t i = 0; i < args.size(); ++i) text += (i ? ", " : "") + text_.at(args[i]);
  return add_term(TermKind::kCompound, functor, args, 0, text + ")", compound_key(functor, args));
}

std::int64_t FixtureDb::intern(const Term& term) {
  switch (term.kind()) {
    case TermKind::kInteger:
      return integer(term.int_value());
    case TermKind::kCompound: {
      std::vector<std::int64_t> args;
      for (const Term& a : term.args()) args.push_back(intern(a));
      return compound(term.name(), args);
    }
    default:
      return atom(term.name());
  }
}

std::int64_t FixtureDb::term(std::string_view text) {
  return intern(parse_term(text));
}

std::int64_t FixtureDb::designator(std::int64_t episode, TimeNs t_created) {
  ++designators_;
  const std::int64_t id =
      add_term(TermKind::kDesignator, "", {}, episode, "Desig#" + std::to_string(designators_),
               designator_key(episode, static_cast<std::uint64_t>(designators_)));
  exec("INSERT INTO designators VALUES (" + std::to_string(id) + ", " + std::to_string(episode) + ", " +
       std::to_string(designators_) + ", 'object', " + std::to_string(t_created) + ")");
  return id;
}

std::int64_t FixtureDb::episode(const std::string& name, TimeNs duration, const std::string& uuid) {
  static int counter = 0;
  ++counter;
  const std::string id =
      uuid.empty() ? "00000000-0000-4000-8000-" + std::to_string(100000000000 + counter) : uuid;
  exec(
      "INSERT INTO episodes (uuid, name, scenario, wall_start_ns, duration_ns, integrity, imported_at) "
      "VALUES (" +
      quote(id) + ", " + quote(name) + ", 'test', " + std::to_string(counter) + ", " +
      std::to_string(duration) + ", 'complete', '2026-01-01T00:00:00Z')");
  return sqlite3_last_insert_rowid(db_);
}

std::int64_t FixtureDb::task(std::int64_t episode, std::int64_t parent, const std::string& name,
                             std::int64_t goal, TimeNs t_start, TimeNs t_end, const std::string& outcome) {
  const bool ended = t_end >= 0 && t_end != kOpenEnd;
  const std::int64_t name_id = atom(name);
  const std::int64_t outcome_id = outcome.empty() ? 0 : atom(outcome);
  exec("INSERT INTO tasks (episode, log_id, parent, name, goal, t_start, t_end, outcome) VALUES (" +
       std::to_string(episode) + ", " + std::to_string(next_log_id_++) + ", " + null_or(parent) + ", " +
       std::to_string(name_id) + ", " + null_or(goal) + ", " + std::to_string(t_start) + ", " +
       (ended ? std::to_string(t_end) : std::string("NULL")) + ", " + null_or(outcome_id) + ")");
  const std::int64_t id = sqlite3_last_insert_rowid(db_);
  parent_[id] = parent;
  int depth = 1;
  for (std::int64_t a = parent; a != 0; a = parent_[a], ++depth) {
    exec("INSERT INTO task_closure VALUES (" + std::to_string(a) + ", " + std::to_string(id) + ", " +
         std::to_string(depth) + ")");
  }
  const std::int64_t active = atom("Active");
  exec("INSERT INTO task_status VALUES (" + std::to_string(id) + ", " + std::to_string(active) + ", " +
       std::to_string(t_start) + ", " + std::to_string(ended ? t_end : kOpenEnd) + ")");
  if (ended && outcome_id != 0) {
    exec("INSERT INTO task_status VALUES (" + std::to_string(id) + ", " + std::to_string(outcome_id) + ", " +
         std::to_string(t_end) + ", " + std::to_string(kOpenEnd) + ")");
  }
  return id;
}

std::int64_t FixtureDb::failure(std::int64_t episode, std::int64_t task, const std::string& cls, TimeNs t) {
  exec("INSERT INTO failures (episode, log_id, task, class, t) VALUES (" + std::to_string(episode) + ", " +
       std::to_string(next_log_id_++) + ", " + std::to_string(task) + ", " + std::to_string(atom(cls)) +
       ", " + std::to_string(t) + ")");
  return sqlite3_last_insert_rowid(db_);
}

void FixtureDb::occasion(std::int64_t episode, std::int64_t term, TimeNs t_begin, TimeNs t_end) {
  exec("INSERT INTO occasions VALUES (" + std::to_string(episode) + ", " + std::to_string(term) + ", " +
       std::to_string(t_begin) + ", " + std::to_string(t_end) + ")");
}

void FixtureDb::event(std::int64_t episode, std::int64_t term, TimeNs t) {
  exec("INSERT INTO events VALUES (" + std::to_string(episode) + ", " + std::to_string(term) + ", " +
       std::to_string(t) + ")");
}

void FixtureDb::pose(std::int64_t episode, const std::string& frame, TimeNs t, double x, double y) {
  pose_stream(episode, frame, {{t, {x, y, 0, 1, 0, 0, 0}}});
}

void FixtureDb::pose_stream(std::int64_t episode, const std::string& frame,
                            const std::vector<std::pair<TimeNs, std::vector<double>>>& samples) {
  const std::int64_t f = atom(frame);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const TimeNs end = i + 1 < samples.size() ? samples[i + 1].first : kOpenEnd;
    std::ostringstream sql;
    sql << "INSERT INTO poses (episode, frame, t, t_end, x, y, z, qw, qx, qy, qz) VALUES (" << episode << ", "
        << f << ", " << samples[i].first << ", " << end;
    for (double d : samples[i].second) sql << ", " << d;
    sql << ")";
    exec(sql.str());
  }
}

}  // namespace cramq::testing
