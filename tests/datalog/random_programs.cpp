#include "random_programs.h"

#include <set>

namespace cramq::datalog::testing {

Generated Generator::make() {
  Generated g;
  const char* consts[] = {"A", "B", "C", "D", "F(A)", "F(B)", "G(A, B)", "G(C, F(A))"};
  // EDB: E (2), L (1), N (2, nested terms).
  std::string s;
  for (int i = 0; i < 3 + pick(6); ++i)
    s += "E(" + std::string(consts[pick(4)]) + ", " + consts[pick(4)] + ").\n";
  for (int i = 0; i < 1 + pick(3); ++i) s += "L(" + std::string(consts[pick(4)]) + ").\n";
  for (int i = 0; i < 1 + pick(3); ++i)
    s += "N(" + std::string(consts[pick(8)]) + ", " + consts[pick(4)] + ").\n";
  g.arity = {{"E", 2}, {"L", 1}, {"N", 2}};
  // IDB: level 0: P, Q (mutual recursion possible); level 1: R, S (may negate level 0); level 2: C (count).
  std::vector<std::vector<std::string>> levels = {{"P", "Q"}, {"R", "S"}, {"Cnt"}};
  for (const auto& lv : levels)
    for (const std::string& p : lv) g.arity[p] = p == "Cnt" ? 2 : 1 + pick(2);
  for (std::size_t level = 0; level < levels.size(); ++level) {
    for (const std::string& p : levels[level]) {
      int rules = p == "Cnt" ? 1 : 1 + pick(3);
      for (int r = 0; r < rules; ++r) s += rule(g, p, level, levels) + "\n";
    }
  }
  g.text = s;
  g.levels = levels;
  return g;
}

std::string Generator::rule(Generated& g, const std::string& head, std::size_t level,
                            const std::vector<std::vector<std::string>>& levels) {
  std::vector<std::string> positive_preds = {"E", "L", "N", "E"};
  for (std::size_t l = 0; l <= level && l < 2; ++l)
    for (const std::string& p : levels[l]) positive_preds.push_back(p);
  if (head == "Cnt") positive_preds = {"E", "N", "P", "Q", "R", "S"};
  const char* vars[] = {"x", "y", "z", "w"};
  std::vector<std::string> body;
  std::set<std::string> bound;
  int atoms = 1 + pick(3);
  for (int i = 0; i < atoms; ++i) {
    std::string p = positive_preds[static_cast<std::size_t>(pick(static_cast<int>(positive_preds.size())))];
    std::string a = p + "(";
    for (int k = 0; k < g.arity[p]; ++k) {
      int kind = pick(10);
      std::string arg;
      if (kind == 0)
        arg = "A";
      else if (kind == 1 && p == "N" && k == 0)
        arg = std::string(pick(2) ? "F(" : "G(") + vars[pick(4)] + (arg.empty() && pick(2) ? "" : "") + ")";
      else if (kind == 2)
        arg = "_";
      else
        arg = vars[pick(4)];
      if (arg.rfind("G(", 0) == 0) arg = "G(" + std::string(vars[pick(4)]) + ", " + vars[pick(4)] + ")";
      a += (k ? ", " : "") + arg;
      for (const char* v : vars)
        if (arg.find(v) != std::string::npos) bound.insert(v);
    }
    body.push_back(a + ")");
  }
  std::vector<std::string> bv(bound.begin(), bound.end());
  if (bv.empty()) {
    body.push_back("L(x)");
    bv.push_back("x");
  }
  // Negation of a lower level, and an inequality.
  if (level >= 1 && head != "Cnt" && pick(2)) {
    const auto& lower = levels[static_cast<std::size_t>(pick(static_cast<int>(level)))];
    std::string p = lower[static_cast<std::size_t>(pick(static_cast<int>(lower.size())))];
    std::string a = "not " + p + "(";
    for (int k = 0; k < g.arity[p]; ++k)
      a += (k ? ", " : "") + (pick(4) == 0 ? std::string("_")
                                           : bv[static_cast<std::size_t>(pick(static_cast<int>(bv.size())))]);
    body.push_back(a + ")");
  }
  if (bv.size() >= 2 && pick(4) == 0) body.push_back(bv[0] + " != " + bv[1]);
  std::string h = head + "(";
  if (head == "Cnt") {
    h += bv[0] + ", count(" + bv[static_cast<std::size_t>(pick(static_cast<int>(bv.size())))] + ")";
  } else {
    for (int k = 0; k < g.arity[head]; ++k)
      h += (k ? ", " : "") + (pick(8) == 0 ? std::string("B")
                                           : bv[static_cast<std::size_t>(pick(static_cast<int>(bv.size())))]);
  }
  std::string out = h + ") :- ";
  for (std::size_t i = 0; i < body.size(); ++i) out += (i ? ", " : "") + body[i];
  return out + ".";
}

}  // namespace cramq::datalog::testing
