// The explanations of provenance.h as text (an indented tree) and as JSON.
#include <nlohmann/json.hpp>

#include "cramq/datalog/provenance.h"

namespace cramq::datalog {

namespace {

const char* kind_name(ProofNode::Kind k) {
  switch (k) {
    case ProofNode::Kind::kAnswer:
      return "answer";
    case ProofNode::Kind::kRule:
      return "rule";
    case ProofNode::Kind::kFact:
      return "fact";
    case ProofNode::Kind::kStored:
      return "stored";
    case ProofNode::Kind::kComputed:
      return "computed";
    case ProofNode::Kind::kNegation:
      return "negation";
    case ProofNode::Kind::kComparison:
      return "comparison";
    case ProofNode::Kind::kAggregate:
      return "aggregate";
    case ProofNode::Kind::kNotExpanded:
      return "not-expanded";
  }
  return "?";
}

// `lib/errors.dl` for `/usr/share/cramq/lib/errors.dl`: the file and its directory, the same on every
// machine, so that explanations diff cleanly.
std::string short_file(const std::string& path) {
  const std::size_t last = path.rfind('/');
  if (last == std::string::npos || last == 0) return path;
  const std::size_t dir = path.rfind('/', last - 1);
  return dir == std::string::npos ? path : path.substr(dir + 1);
}

std::string where(const ProofNode& n) {
  if (n.rule_file.empty()) return {};
  return short_file(n.rule_file) + ":" + std::to_string(n.rule_line);
}

std::string label(const ProofNode& n) {
  switch (n.kind) {
    case ProofNode::Kind::kRule:
      if (n.rule.empty()) return "  (not derived)";
      return "  by " + (where(n).empty() ? n.rule : where(n));
    case ProofNode::Kind::kFact:
      return "  fact " + where(n);
    case ProofNode::Kind::kAggregate:
      return "  aggregate by " + where(n);
    case ProofNode::Kind::kStored:
      return "  stored";
    case ProofNode::Kind::kComputed:
      return "  computed";
    case ProofNode::Kind::kNegation:
      return "  true: no match";
    case ProofNode::Kind::kComparison:
      return "  holds";
    case ProofNode::Kind::kNotExpanded:
      return "  not expanded (--why-depth)";
    default:
      return {};
  }
}

std::string bindings_text(const ProofNode& n) {
  std::string b;
  for (const auto& [name, v] : n.bindings) b += (b.empty() ? "" : ", ") + name + " = " + v.text;
  return b;
}

void text_node(const ProofNode& n, int depth, std::string& out) {
  const std::string pad(static_cast<std::size_t>(2 * depth), ' ');
  const bool group_row = n.literal == "row";  // one row of an aggregate's group
  out += pad + (group_row ? "row: " + bindings_text(n) : n.literal + label(n)) + "\n";
  if (n.kind == ProofNode::Kind::kRule && !group_row && !n.bindings.empty())
    out += pad + "    where " + bindings_text(n) + "\n";
  for (const Evidence& e : n.evidence) out += pad + "    " + e.key + ": " + e.value + "\n";
  for (const ProofNode& c : n.children) text_node(c, depth + 1, out);
}

nlohmann::ordered_json json_node(const ProofNode& n) {
  nlohmann::ordered_json j;
  j["kind"] = kind_name(n.kind);
  j["literal"] = n.literal;
  if (!n.predicate.empty()) j["predicate"] = n.predicate;
  if (!n.rule.empty()) {
    j["rule"] = n.rule;
    j["file"] = short_file(n.rule_file);
    j["line"] = n.rule_line;
  }
  if (!n.bindings.empty()) {
    nlohmann::ordered_json b = nlohmann::ordered_json::object();
    for (const auto& [name, v] : n.bindings) b[name] = v.text;
    j["bindings"] = b;
  }
  if (!n.evidence.empty()) {
    nlohmann::ordered_json e = nlohmann::ordered_json::array();
    for (const Evidence& ev : n.evidence) e.push_back({{"key", ev.key}, {"value", ev.value}});
    j["evidence"] = e;
  }
  if (!n.children.empty()) {
    nlohmann::ordered_json c = nlohmann::ordered_json::array();
    for (const ProofNode& child : n.children) c.push_back(json_node(child));
    j["children"] = c;
  }
  return j;
}

}  // namespace

std::string render_proof_text(const ProofNode& proof) {
  std::string out;
  text_node(proof, 0, out);
  return out;
}

std::string render_why_text(const std::vector<Explanation>& explanations) {
  std::string out;
  for (std::size_t i = 0; i < explanations.size(); ++i) {
    const Explanation& e = explanations[i];
    std::string row;
    for (std::size_t c = 1; c < e.row.size(); ++c) row += (row.empty() ? "" : ", ") + e.row[c].text;
    out +=
        "answer " + std::to_string(i + 1) + ": " + (e.row.empty() ? "" : e.row[0].text) + "  " + row + "\n";
    text_node(e.proof, 1, out);
    if (i + 1 < explanations.size()) out += "\n";
  }
  return out;
}

std::string render_why_json(const QueryResult& result, const std::vector<Explanation>& explanations) {
  nlohmann::ordered_json doc;
  doc["columns"] = result.columns;
  doc["answers"] = nlohmann::ordered_json::array();
  for (const Explanation& e : explanations) {
    nlohmann::ordered_json row = nlohmann::ordered_json::object();
    for (std::size_t c = 0; c < e.row.size() && c < result.columns.size(); ++c)
      row[result.columns[c]] = e.row[c].text;
    doc["answers"].push_back({{"row", row}, {"proof", json_node(e.proof)}});
  }
  return doc.dump(2) + "\n";
}

}  // namespace cramq::datalog
