#include "sql_dialect.h"

#include <cstdio>

#include "lower.h"

namespace cramq::datalog {

namespace {

class SqliteDialect final : public SqlDialect {
 public:
  std::string param(int index) const override { return "?" + std::to_string(index); }
  std::string temp_table(const std::string& name) const override { return "temp." + name; }
  // Untyped columns: SQLite keeps each value's own type (an integer stays one beside a float).
  std::string create_temp_table(const std::string& name, const std::vector<Type>& types) const override {
    std::string s = "CREATE TEMP TABLE " + name + " (ep";
    for (std::size_t i = 0; i < types.size(); ++i) s += ", c" + std::to_string(i);
    return s + ")";
  }
  std::string drop_temp_table(const std::string& name) const override {
    return "DROP TABLE IF EXISTS temp." + name;
  }
  // Untyped but for the rowid key: declared types would give the columns affinities, which change
  // SQLite's plans over the views that read these tables beside `terms`.
  std::string create_program_terms_table() const override {
    return std::string("CREATE TEMP TABLE ") + kProgramTermsTable +
           " (term INTEGER PRIMARY KEY, kind, functor, arity, ival, fval, text)";
  }
  std::string create_program_term_args_table() const override {
    return std::string("CREATE TEMP TABLE ") + kProgramTermArgsTable +
           " (term, pos, arg, PRIMARY KEY (term, pos))";
  }
  bool one_recursive_select() const override { return false; }
  bool poses_seek_by_interval() const override { return true; }
  std::string with_recursive() const override { return "WITH RECURSIVE"; }
  std::string to_real(const std::string& e) const override { return "CAST(" + e + " AS REAL)"; }
  std::string median(const std::string& e) const override { return "cramq_median(" + e + ")"; }
  std::size_t max_join_tables() const override { return 64; }  // SQLite's fixed limit (BMS)
  // likelihood() takes a constant; SQLite still uses the comparison inside for an index.
  std::string with_share(const std::string& condition, double share) const override {
    char number[32];
    std::snprintf(number, sizeof number, "%.6f", share);
    return "likelihood(" + condition + ", " + number + ")";
  }
};

}  // namespace

std::unique_ptr<SqlDialect> make_sqlite_dialect() {
  return std::make_unique<SqliteDialect>();
}

}  // namespace cramq::datalog
