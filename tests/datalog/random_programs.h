// Random stratified Datalog programs over inline facts (recursion, mutual recursion, negation,
// aggregates, nested terms), the same for a seed on every run: differential_test answers them with
// the compiled SQL and a naive evaluator, tests/postgres on SQLite and PostgreSQL.
#pragma once

#include <map>
#include <random>
#include <string>
#include <vector>

namespace cramq::datalog::testing {

struct Generated {
  std::string text;
  std::vector<std::vector<std::string>> levels;  // IDB predicates by stratum
  std::map<std::string, int> arity;
};

class Generator {
 public:
  explicit Generator(unsigned seed) : rng_(seed) {}
  Generated make();

 private:
  int pick(int n) { return static_cast<int>(rng_() % static_cast<unsigned>(n)); }
  std::string rule(Generated& g, const std::string& head, std::size_t level,
                   const std::vector<std::vector<std::string>>& levels);

  std::mt19937 rng_;
};

}  // namespace cramq::datalog::testing
