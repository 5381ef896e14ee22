// The ```datalog blocks of docs/query-language.md, with the line each starts on: the documentation's
// examples, which docs_test runs on the kitchen trace and growth_test on two corpora.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace cramq::datalog::testing {

std::vector<std::pair<int, std::string>> docs_datalog_examples();

}  // namespace cramq::datalog::testing
