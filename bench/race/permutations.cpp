#include "permutations.h"

namespace cramq::bench {

std::string BodyOrders::program_with(const std::vector<std::size_t>& order) const {
  std::string body;
  for (std::size_t i : order) body += (body.empty() ? " " : ", ") + literals[i];
  return before + body + after;
}

BodyOrders split_first_rule(const std::string& program) {
  BodyOrders orders;
  // The race's queries have no strings or comments inside a rule, so nesting is all there is to track.
  std::size_t i = 0;
  while (i < program.size() && (program[i] == '%' || program[i] == '\n' || program[i] == ' ')) {
    if (program[i] == '%') {
      const std::size_t nl = program.find('\n', i);
      i = nl == std::string::npos ? program.size() : nl;
    }
    ++i;
  }
  const std::size_t arrow = program.find(":-", i);
  if (arrow == std::string::npos) return orders;
  int depth = 0;
  std::size_t start = arrow + 2;
  for (std::size_t k = start; k < program.size(); ++k) {
    const char c = program[k];
    if (c == '(') ++depth;
    if (c == ')') --depth;
    const bool end_of_rule = depth == 0 && c == '.' &&
                             (k + 1 == program.size() || program[k + 1] == '\n' || program[k + 1] == ' ');
    if (depth == 0 && (c == ',' || end_of_rule)) {
      std::string literal = program.substr(start, k - start);
      const std::size_t a = literal.find_first_not_of(" \n");
      const std::size_t b = literal.find_last_not_of(" \n");
      orders.literals.push_back(a == std::string::npos ? std::string() : literal.substr(a, b - a + 1));
      start = k + 1;
      if (end_of_rule) {
        orders.before = program.substr(0, arrow + 2);
        orders.after = program.substr(k);
        return orders;
      }
    }
  }
  orders.literals.clear();
  return orders;
}

}  // namespace cramq::bench
