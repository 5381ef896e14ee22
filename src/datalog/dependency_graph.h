// The strongly connected components of the predicate dependency graph, for stratification (check.cpp)
// and for choosing recursive CTEs or the iteration driver (lower.cpp).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace cramq::datalog {

// Tarjan's algorithm over the nodes reachable from `roots` (visited in that order), following
// `successors` (a node absent from it has none). Components come out callees first: every component
// after all the components it reaches. Iterative: a long chain of rules needs no deeper C++ stack.
std::vector<std::vector<std::string>> strongly_connected_components(
    const std::vector<std::string>& roots, const std::map<std::string, std::vector<std::string>>& successors);

}  // namespace cramq::datalog
