// The PostgreSQL dialect. The pose functions and the median are the schema's (cramq_distance,
// cramq_position, cramq_yaw in src/store/postgres/schema.sql) and percentile_cont.
#include "lower.h"
#include "sql_dialect.h"

namespace cramq::datalog {

namespace {

class PostgresDialect final : public SqlDialect {
 public:
  std::string param(int index) const override { return "$" + std::to_string(index); }
  // pg_temp: the session's own temporary schema, which no other session sees.
  std::string temp_table(const std::string& name) const override { return "pg_temp." + name; }
  // Typed columns (PostgreSQL has no untyped ones): ids and times bigint, numbers numeric (an integer
  // stays an integer, as in SQLite), texts text.
  std::string create_temp_table(const std::string& name, const std::vector<Type>& types) const override {
    std::string s = "CREATE TEMP TABLE " + name + " (ep bigint";
    for (std::size_t i = 0; i < types.size(); ++i) {
      const char* type = "bigint";
      if (types[i] == Type::kNumber) type = "numeric";
      if (types[i] == Type::kString) type = "text";
      s += ", c" + std::to_string(i) + " " + type;
    }
    return s + ")";
  }
  std::string drop_temp_table(const std::string& name) const override {
    return "DROP TABLE IF EXISTS pg_temp." + name;
  }
  std::string create_program_terms_table() const override {
    return std::string("CREATE TEMP TABLE ") + kProgramTermsTable +
           " (term bigint PRIMARY KEY, kind bigint, functor text, arity bigint, ival bigint, fval double "
           "precision, text text)";
  }
  std::string create_program_term_args_table() const override {
    return std::string("CREATE TEMP TABLE ") + kProgramTermArgsTable +
           " (term bigint, pos bigint, arg bigint, PRIMARY KEY (term, pos))";
  }
  bool one_recursive_select() const override { return true; }
  bool poses_seek_by_interval() const override { return false; }
  std::string with_recursive() const override { return "WITH RECURSIVE"; }
  std::string to_real(const std::string& e) const override { return "CAST(" + e + " AS double precision)"; }
  // The mean of the two middle values for an even count, as SQLite's cramq_median.
  std::string median(const std::string& e) const override {
    return "percentile_cont(0.5) WITHIN GROUP (ORDER BY CAST(" + e + " AS double precision))";
  }
  // PostgreSQL's planner takes no hint; its own statistics (pg_stats) estimate the condition.
  std::size_t max_join_tables() const override { return 0; }
  std::string with_share(const std::string& condition, double) const override { return condition; }
};

}  // namespace

std::unique_ptr<SqlDialect> make_postgres_dialect() {
  return std::make_unique<PostgresDialect>();
}

}  // namespace cramq::datalog
