// matches_pattern (provenance.h): which answers `--why 'Pattern'` explains.
#include <string>

#include "cramq/datalog/provenance.h"
#include "diagnostics.h"
#include "lexer.h"
#include "parser.h"

namespace cramq::datalog {

namespace {

constexpr char kWildcard = '\x01';

// The pattern's text with each variable and `_` as one wildcard character.
std::string skeleton(const Expr& e) {
  if (e.kind == ExprKind::kVar || e.kind == ExprKind::kAnon) return std::string(1, kWildcard);
  if (e.kind != ExprKind::kCompound) return expr_to_string(e);
  std::string s = e.name + "(";
  for (std::size_t i = 0; i < e.args.size(); ++i) s += (i ? ", " : "") + skeleton(e.args[i]);
  return s + ")";
}

// A wildcard matches one argument's text: non-empty, parentheses and quotes balanced, no `,` outside them.
bool glob(const std::string& p, std::size_t i, const std::string& t, std::size_t j) {
  if (i == p.size()) return j == t.size();
  if (p[i] != kWildcard) return j < t.size() && p[i] == t[j] && glob(p, i + 1, t, j + 1);
  int depth = 0;
  char quote = 0;
  for (std::size_t k = j; k < t.size(); ++k) {
    const char c = t[k];
    if (quote) {
      if (c == '\\')
        ++k;
      else if (c == quote)
        quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '(') {
      ++depth;
    } else if (c == ')') {
      if (depth == 0) return false;
      --depth;
    } else if (c == ',' && depth == 0) {
      return false;
    }
    if (depth == 0 && !quote && glob(p, i + 1, t, k + 1)) return true;
  }
  return false;
}

bool matches(const Expr& pattern, const Value& v) {
  if (pattern.kind == ExprKind::kVar || pattern.kind == ExprKind::kAnon) return true;
  if (pattern.kind == ExprKind::kWallTime) return v.kind == ValueKind::kWallTime && v.id == pattern.ival;
  if (pattern.kind == ExprKind::kTime || pattern.kind == ExprKind::kInt) {
    if (v.kind == ValueKind::kTime || v.kind == ValueKind::kTask || v.kind == ValueKind::kFailure)
      return v.id == pattern.ival;
    if (v.kind == ValueKind::kNumber) return v.number == static_cast<double>(pattern.ival);
  }
  if (pattern.kind == ExprKind::kString && (v.kind == ValueKind::kString || v.kind == ValueKind::kEpisode))
    return v.text == pattern.name;
  return glob(skeleton(pattern), 0, v.text, 0);
}

}  // namespace

Result<bool> matches_pattern(std::string_view pattern, const std::vector<Value>& row) {
  SourceSet sources;
  const int source = sources.add("--why", "?- " + std::string(pattern) + ".");
  DiagnosticSink sink(sources);
  std::vector<Token> tokens = lex(source, sources.get(source).text, sink);
  Program p = parse(tokens, sink);
  if (sink.has_errors() || p.clauses.size() != 1 || p.clauses[0].body.size() != 1 ||
      p.clauses[0].body[0].kind != LiteralKind::kAtom)
    return Status::invalid_argument("--why: `" + std::string(pattern) +
                                    "` is not one atom (write the answer's shape, e.g. `Name(Cup1, _)`)");
  const Atom& a = p.clauses[0].body[0].atom;
  if (a.args.size() + 1 != row.size())
    return Status::invalid_argument("--why: `" + std::string(pattern) + "` has " +
                                    std::to_string(a.args.size()) + " arguments, the answers have " +
                                    std::to_string(row.size() - 1) + " columns");
  for (std::size_t i = 0; i < a.args.size(); ++i)
    if (!matches(a.args[i], row[i + 1])) return false;
  return true;
}

}  // namespace cramq::datalog
