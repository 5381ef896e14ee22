// The orders of a rule body for the race's permutation columns (issue 13: "every permutation of the
// body's literals"): the first rule of a race query file, its body split into top-level literals.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace cramq::bench {

struct BodyOrders {
  std::vector<std::string> literals;  // as written
  // The program with the first rule's body in the order `order` (indices into literals).
  std::string program_with(const std::vector<std::size_t>& order) const;

  std::string before;  // the program up to and including ":-"
  std::string after;   // from the rule's final "." on
};

// Splits the first rule (`Head :- l1, ..., ln.`) of `program`; % comments before it are kept in
// `before`. Empty literals when the program has no rule.
BodyOrders split_first_rule(const std::string& program);

}  // namespace cramq::bench
