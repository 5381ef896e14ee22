// Small cramq databases built row by row for the tests of every component that reads the SQL tables
// (datalog, report, cli): the store's schema (src/store/schema.sql) with the rows an import of a log
// with these tasks, failures, occasions, events and poses would hold, inserted directly so that
// answers are checked independently of the importer. Included as "common/fixture_db.h".
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cramq/core/term.h"
#include "cramq/core/time.h"
#include "cramq/store/database.h"

namespace cramq::testing {

inline constexpr std::int64_t kSec = kNanosPerSecond;

inline constexpr TimeNs operator""_s(unsigned long long s) {
  return static_cast<TimeNs>(s) * kNanosPerSecond;
}
inline constexpr TimeNs operator""_ms(unsigned long long ms) {
  return static_cast<TimeNs>(ms) * kNanosPerMilli;
}

// Parses the paper's notation for fixtures: atoms, integers and compounds (no strings or floats).
// Text that is not such a term fails the running test and yields the atom `?`.
Term parse_term(std::string_view text);

// The file `<build>/test-dbs/<name>.db`, for tests that address a fixture by name.
std::string fixture_db_path(const std::string& name);

// Rows are written in one transaction, committed by commit() or when the object dies: another
// connection (an engine, the CLI) sees them only then; handle() sees them at once. SQL errors fail
// the running test (ADD_FAILURE) and the build goes on. Not copyable: it owns the connection.
class FixtureDb {
 public:
  // ":memory:" or a file path (an existing file is replaced, missing directories are created).
  explicit FixtureDb(const std::string& path = ":memory:");
  ~FixtureDb();
  FixtureDb(const FixtureDb&) = delete;
  FixtureDb& operator=(const FixtureDb&) = delete;

  const std::string& path() const { return path_; }
  sqlite3* handle() const { return db_; }
  // The same connection as a store::Database (borrowed: this fixture still owns and closes it).
  store::Database& database();
  void exec(const std::string& sql);
  // Makes the rows so far visible to other connections; later rows go into a new transaction.
  void commit();

  // Terms, hash-consed with the importer's keys (docs/schema.md) so that the engine finds them.
  std::int64_t atom(const std::string& name);
  std::int64_t integer(std::int64_t value);
  std::int64_t compound(const std::string& functor, const std::vector<std::int64_t>& args);
  std::int64_t term(std::string_view text);  // parse_term(text), interned
  // A designator term of `episode` with its designators row; named Desig#N in this fixture.
  std::int64_t designator(std::int64_t episode, TimeNs t_created);
  // The rendered text of a term made here.
  std::string text(std::int64_t term) const { return text_.at(term); }

  // uuid "" = a fresh one per episode.
  std::int64_t episode(const std::string& name, TimeNs duration = 0, const std::string& uuid = "");
  // A task with its closure rows and status intervals (Active from start to end, then the outcome).
  // parent 0 = top level; goal 0 = none; outcome "" = unknown; t_end kOpenEnd or negative = never
  // ended (stored as NULL).
  std::int64_t task(std::int64_t episode, std::int64_t parent, const std::string& name, std::int64_t goal,
                    TimeNs t_start, TimeNs t_end, const std::string& outcome);
  std::int64_t failure(std::int64_t episode, std::int64_t task, const std::string& cls, TimeNs t);
  void occasion(std::int64_t episode, std::int64_t term, TimeNs t_begin, TimeNs t_end = kOpenEnd);
  void event(std::int64_t episode, std::int64_t term, TimeNs t);
  // One planar sample of `frame` (z 0, identity rotation), open to the end.
  void pose(std::int64_t episode, const std::string& frame, TimeNs t, double x, double y);
  // Samples of `frame` (x y z qw qx qy qz), each until the next (the last is open).
  void pose_stream(std::int64_t episode, const std::string& frame,
                   const std::vector<std::pair<TimeNs, std::vector<double>>>& samples);

 private:
  std::int64_t add_term(TermKind kind, const std::string& functor, const std::vector<std::int64_t>& args,
                        std::int64_t ival, const std::string& text, const std::string& key);
  std::int64_t intern(const Term& term);
  std::string path_;
  sqlite3* db_ = nullptr;
  std::unique_ptr<store::Database> database_;  // borrows db_; destroyed before db_ is closed
  std::map<std::string, std::int64_t> keys_;
  std::map<std::int64_t, std::string> text_;
  std::map<std::int64_t, std::int64_t> parent_;
  std::int64_t next_log_id_ = 1;
  std::int64_t designators_ = 0;
};

}  // namespace cramq::testing
