#include "docs_examples.h"

#include <fstream>

namespace cramq::datalog::testing {

std::vector<std::pair<int, std::string>> docs_datalog_examples() {
  std::ifstream in(std::string(CRAMQ_SOURCE_DIR) + "/docs/query-language.md");
  std::vector<std::pair<int, std::string>> blocks;
  std::string line, current;
  int line_no = 0, start = 0;
  bool inside = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!inside && line == "```datalog") {
      inside = true;
      start = line_no;
      current.clear();
    } else if (inside && line == "```") {
      inside = false;
      blocks.emplace_back(start, current);
    } else if (inside) {
      current += line + "\n";
    }
  }
  return blocks;
}

}  // namespace cramq::datalog::testing
