// Builds small cramq databases row by row for the report tests: the schema is src/store/schema.sql,
// the rows are what an import of a log with these tasks, failures, occasions and poses would hold.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <sqlite3.h>

#include "cramq/core/term.h"
#include "cramq/core/time.h"

namespace cramq::report::testing {

// Parses the paper's notation for the test fixtures: atoms, integers, compounds (no strings/floats).
Term parse_term(std::string_view text);

inline constexpr TimeNs operator""_s(unsigned long long s) {
  return static_cast<TimeNs>(s) * kNanosPerSecond;
}
inline constexpr TimeNs operator""_ms(unsigned long long ms) {
  return static_cast<TimeNs>(ms) * kNanosPerMilli;
}

class TestDatabase {
 public:
  // ":memory:" or a file path (an existing file is replaced).
  explicit TestDatabase(const std::string& path = ":memory:");
  ~TestDatabase();
  TestDatabase(const TestDatabase&) = delete;
  TestDatabase& operator=(const TestDatabase&) = delete;

  sqlite3* handle() const { return db_; }

  std::int64_t term(std::string_view text);  // interned by its text
  std::int64_t episode(const std::string& name, TimeNs duration, const std::string& uuid = "");
  // goal "" = none; outcome "" = unknown; t_end kOpenEnd = never ended (stored as NULL).
  std::int64_t task(std::int64_t episode, std::int64_t parent, const std::string& name,
                    const std::string& goal, TimeNs t_start, TimeNs t_end, const std::string& outcome);
  std::int64_t failure(std::int64_t episode, std::int64_t task, const std::string& cls, TimeNs t);
  void occasion(std::int64_t episode, const std::string& term, TimeNs t_begin, TimeNs t_end = kOpenEnd);
  void pose(std::int64_t episode, const std::string& frame, TimeNs t, double x, double y);
  void exec(const std::string& sql);

 private:
  std::int64_t intern(const Term& t);
  sqlite3* db_ = nullptr;
  std::int64_t next_log_id_ = 1;
};

}  // namespace cramq::report::testing
