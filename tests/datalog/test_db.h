// Builds small episode databases for the datalog tests: the store's schema (src/store/schema.sql)
// with rows inserted directly, so the answers are checked independently of the importer.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace cramq::datalog::testing {

inline constexpr std::int64_t kOpen = INT64_MAX;
inline constexpr std::int64_t kSec = 1'000'000'000;

class TestDb {
 public:
  // Creates a fresh database file named after the running test.
  explicit TestDb(const std::string& name);
  ~TestDb();
  const std::string& path() const { return path_; }
  sqlite3* db() { return db_; }
  void exec(const std::string& sql);

  std::int64_t atom(const std::string& name);
  std::int64_t integer(std::int64_t v);
  std::int64_t compound(const std::string& functor, const std::vector<std::int64_t>& args);
  std::int64_t episode(const std::string& name);
  // Adds a task (closure rows included). parent 0 = top level; t_end < 0 = never ended.
  std::int64_t task(std::int64_t episode, std::int64_t parent, const std::string& name, std::int64_t goal,
                    std::int64_t t_start, std::int64_t t_end, const std::string& outcome);
  std::int64_t failure(std::int64_t episode, std::int64_t task, const std::string& cls, std::int64_t t);
  void occasion(std::int64_t episode, std::int64_t term, std::int64_t t_begin, std::int64_t t_end);
  void event(std::int64_t episode, std::int64_t term, std::int64_t t);
  // Pose samples of `frame`, each until the next (the last is open).
  void pose_stream(std::int64_t episode, const std::string& frame,
                   const std::vector<std::pair<std::int64_t, std::vector<double>>>& samples);
  std::int64_t designator(std::int64_t episode, std::int64_t t_created);
  std::string text(std::int64_t term) const { return text_.at(term); }

 private:
  std::int64_t add_term(int kind, const std::string& functor, const std::vector<std::int64_t>& args,
                        std::int64_t ival, double fval, const std::string& text, const std::string& key);
  std::string path_;
  sqlite3* db_ = nullptr;
  std::map<std::string, std::int64_t> keys_;
  std::map<std::int64_t, std::string> text_;
  std::map<std::int64_t, std::int64_t> parent_;
  std::int64_t next_log_id_ = 1;
  std::int64_t designators_ = 0;
};

}  // namespace cramq::datalog::testing
