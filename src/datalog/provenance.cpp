#include "cramq/datalog/provenance.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include "cramq/core/term.h"
#include "cramq/core/time.h"

#include <sqlite3.h>

#include "compiler.h"
#include "diagnostics.h"
#include "parser.h"
#include "provenance_evidence.h"
#include "provenance_terms.h"
#include "provenance_witness.h"
#include "sql_session.h"

namespace cramq::datalog {

namespace {

bool same(const Value& a, const Value& b) {
  if (a.kind == ValueKind::kNumber || b.kind == ValueKind::kNumber) return a.number == b.number;
  if (a.id >= kProgramTermBase || b.id >= kProgramTermBase) return a.text == b.text;  // ids are per run
  return a.kind == b.kind && a.id == b.id && (a.kind != ValueKind::kString || a.text == b.text);
}

// The program text without its query clause (the query's span blanked), so that a witness query can
// be appended: the program's own rules and includes stay, at the same lines.
std::string rules_of(std::string_view program, const Compilation& comp) {
  std::string text(program);
  for (const auto& unit : comp.units) {
    if (!unit->is_main) continue;
    for (const Clause& c : unit->program.clauses) {
      // `Name.` prints a predicate: parsed as a fact, it is the query all the same.
      if (c.kind != ClauseKind::kQuery && &c != comp.resolved.query) continue;
      for (std::uint32_t i = c.span.begin; i < c.span.end && i < text.size(); ++i)
        if (text[i] != '\n') text[i] = ' ';
    }
  }
  return text;
}

class Explainer {
 public:
  Explainer(QueryEngine& engine, SqlSession& session, const Compilation& comp, std::string rules,
            const WhyOptions& options)
      : terms_(session), evidence_(session, terms_), comp_(comp), sink_(comp.sources), options_(options) {
    search_.engine = &engine;
    search_.terms = &terms_;
    search_.program = &comp.resolved;
    search_.rules = std::move(rules);
  }

  Status status() const { return status_; }
  void set_answers(std::size_t n) { answers_ = n; }
  // The witness queries run so far and their VM steps.
  std::pair<int, std::int64_t> cost() const { return {search_.queries, search_.vm_steps}; }

  ProofNode answer(const std::vector<Value>& row) {
    ProofNode root;
    root.kind = ProofNode::Kind::kAnswer;
    const std::int64_t episode = row.empty() ? 0 : row[0].id;
    root.episode = episode;
    root.args.assign(row.begin() + (row.empty() ? 0 : 1), row.end());
    for (Value& v : root.args) shown(v);
    described_.clear();
    const ResolvedProgram& p = comp_.resolved;
    root.predicate = p.query_pred;
    if (episode != 0) root.evidence = evidence_.episode(episode);
    if (const Clause* q = p.synthesized_query.get()) {
      root.literal = "?- " + clause_body_text(*q) + ".";
      Substitution bound;
      for (std::size_t i = 0; i < q->head.args.size() && i < root.args.size(); ++i)
        bound[q->head.args[i].name] = root.args[i];
      ProofNode body;
      // The answer row binds every variable of the query's body: it is the witness itself.
      const Clause& named = normalized(*q);
      if (binds_every_variable(named, bound)) {
        Substitution w = bound;
        if (episode != 0) w[kImplicitEpisode] = row[0];
        for (auto& [name, v] : w) shown(v);
        if (instantiate_body(named, w, 0, body)) {
          root.bindings = std::move(body.bindings);
          root.children = std::move(body.children);
          return root;
        }
        body = ProofNode{};
      }
      if (prove_body(*q, bound, episode, 0, body)) {
        root.bindings = std::move(body.bindings);
        root.children = std::move(body.children);
      } else {
        root.evidence.push_back({"no witness", "the query's body has no match for this answer"});
      }
      return root;
    }
    auto def = p.preds.find(p.query_pred);
    if (def == p.preds.end()) return root;
    ProofNode node = prove(def->second, root.args, episode, 1);
    root.literal = node.literal;
    root.children.push_back(std::move(node));
    return root;
  }

 private:
  static void variables(const Expr& e, std::set<std::string>& out) {
    if (e.kind == ExprKind::kVar) out.insert(e.name);
    for (const Expr& a : e.args) variables(a, out);
  }
  static bool binds_every_variable(const Clause& c, const Substitution& bound) {
    std::set<std::string> vars;
    for (const Literal& l : c.body) {
      if (l.kind == LiteralKind::kCompare) {
        variables(l.lhs, vars);
        variables(l.rhs, vars);
      } else {
        for (const Expr& a : l.atom.args) variables(a, vars);
        if (l.atom.episode) vars.insert(*l.atom.episode);
      }
    }
    for (const std::string& v : vars)
      if (!bound.count(v)) return false;
    return true;
  }

  static std::string clause_body_text(const Clause& c) {
    std::string s;
    for (const Literal& l : c.body) s += (s.empty() ? "" : ", ") + literal_to_string(l);
    return s;
  }

  // The value of argument `e` under `s` (a constant's term id; a pattern grounded by the substitution).
  Value value_of(const Expr& e, const Substitution& s, Type position) {
    Value v;
    switch (e.kind) {
      case ExprKind::kVar: {
        auto it = s.find(e.name);
        if (it != s.end()) return it->second;
        v.text = e.name;
        return v;
      }
      case ExprKind::kTime:
        v.kind = ValueKind::kTime;
        v.id = e.ival;
        v.number = static_cast<double>(e.ival);
        v.text = format_time(e.ival);
        return v;
      case ExprKind::kWallTime:
        v.kind = ValueKind::kWallTime;
        v.id = e.ival;
        v.number = static_cast<double>(e.ival);
        v.text = format_wall_time(e.ival);
        return v;
      case ExprKind::kInt:
      case ExprKind::kFloat:
        if (position == Type::kTask || position == Type::kFailure) {
          v.kind = position == Type::kTask ? ValueKind::kTask : ValueKind::kFailure;
          v.id = e.ival;
          v.text = (position == Type::kTask ? "Task#" : "Failure#") + std::to_string(e.ival);
          shown(v);
          return v;
        }
        if (position == Type::kNumber || position == Type::kTime) {
          v.kind = position == Type::kTime ? ValueKind::kTime : ValueKind::kNumber;
          v.number = e.kind == ExprKind::kInt ? static_cast<double>(e.ival) : e.fval;
          v.id = e.kind == ExprKind::kInt ? e.ival : static_cast<std::int64_t>(e.fval);
          v.text = expr_to_string(e);
          return v;
        }
        break;
      case ExprKind::kAnon:
        v.text = "_";
        return v;
      case ExprKind::kArith:
        return arithmetic(e, s);
      case ExprKind::kString:
        if (position == Type::kString) {
          v.kind = ValueKind::kString;
          v.text = e.name;
          return v;
        }
        break;
      default:
        break;
    }
    // A term: ground it with the substitution's terms and find it in the database.
    std::optional<Expr> ground = grounded(e, s);
    v.kind = ValueKind::kTerm;
    v.text = ground ? expr_to_string(*ground) : rendered(e, s);
    if (ground)
      if (std::optional<std::int64_t> id = terms_.id(*ground)) {
        v.id = *id;
        v.text = evidence_.term_text(*id);
      }
    return v;
  }

  // `a op b` on the witness's values: times stay times under + and - (and times a number), as in SQL;
  // a wall-clock time plus or minus a time is one, two differ by a time (arith_type).
  Value arithmetic(const Expr& e, const Substitution& s) {
    const Value a = value_of(e.args[0], s, Type::kNumber);
    const Value b = value_of(e.args[1], s, Type::kNumber);
    auto is_time = [](const Value& v) {
      return v.kind == ValueKind::kTime || v.kind == ValueKind::kWallTime;
    };
    auto number = [&](const Value& v) { return is_time(v) ? static_cast<double>(v.id) : v.number; };
    auto type = [](const Value& v) {
      return v.kind == ValueKind::kTime       ? Type::kTime
             : v.kind == ValueKind::kWallTime ? Type::kWallTime
                                              : Type::kNumber;
    };
    const double x = number(a), y = number(b);
    const bool time = (a.kind == ValueKind::kTime || b.kind == ValueKind::kTime) && e.op != '/';
    const Type t = arith_type(e.op, type(a), type(b));
    Value v;
    v.kind = t == Type::kWallTime       ? ValueKind::kWallTime
             : t == Type::kTime || time ? ValueKind::kTime
                                        : ValueKind::kNumber;
    v.number = e.op == '+' ? x + y : e.op == '-' ? x - y : e.op == '*' ? x * y : (y != 0 ? x / y : 0.0);
    v.id = static_cast<std::int64_t>(std::llround(v.number));
    // Wall-clock times are near 2^61 ns, beyond a double's 53 bits: their sums and differences are exact
    // only in integers.
    if (is_time(a) && is_time(b) && (e.op == '+' || e.op == '-'))
      v.id = e.op == '+' ? a.id + b.id : a.id - b.id;
    v.text = v.kind == ValueKind::kTime       ? format_time(v.id)
             : v.kind == ValueKind::kWallTime ? format_wall_time(v.id)
                                              : format_float(v.number);
    return v;
  }

  std::optional<Expr> grounded(const Expr& e, const Substitution& s) {
    if (e.kind == ExprKind::kVar) {
      auto it = s.find(e.name);
      if (it == s.end() || it->second.kind != ValueKind::kTerm) return std::nullopt;
      return terms_.expr(it->second.id);
    }
    if (e.kind == ExprKind::kAnon || e.kind == ExprKind::kArith || e.kind == ExprKind::kAggregate)
      return std::nullopt;
    Expr out = e;
    out.args.clear();
    for (const Expr& a : e.args) {
      std::optional<Expr> g = grounded(a, s);
      if (!g) return std::nullopt;
      out.args.push_back(std::move(*g));
    }
    return out;
  }

  // `e` with each variable replaced by its value's text.
  std::string rendered(const Expr& e, const Substitution& s) {
    if (e.kind == ExprKind::kVar) {
      auto it = s.find(e.name);
      return it == s.end() ? e.name : it->second.text;
    }
    if (e.kind == ExprKind::kCompound) {
      std::string out = e.name + "(";
      for (std::size_t i = 0; i < e.args.size(); ++i) out += (i ? ", " : "") + rendered(e.args[i], s);
      return out + ")";
    }
    if (e.kind == ExprKind::kArith)
      return rendered(e.args[0], s) + " " + std::string(1, e.op) + " " + rendered(e.args[1], s);
    return expr_to_string(e);
  }

  std::vector<Type> positions(const Atom& a) const {
    if (const BuiltinInfo* b = find_builtin(a.pred, a.closure, a.args.size())) return b->columns;
    auto it = comp_.resolved.preds.find(PredicateDef::key_of(a.pred, a.closure, a.args.size()));
    if (it != comp_.resolved.preds.end()) return it->second.types;
    return std::vector<Type>(a.args.size(), Type::kUnknown);
  }

  std::string atom_text(const std::string& name, const std::vector<Value>& args) const {
    std::string s = name + "(";
    for (std::size_t i = 0; i < args.size(); ++i) s += (i ? ", " : "") + args[i].text;
    return s + ")";
  }

  std::string cycle_key(const PredicateDef& def, const std::vector<Value>& args, std::int64_t episode) const {
    std::string key = def.key() + "@" + std::to_string(episode);
    for (const Value& v : args) key += "," + std::to_string(v.id) + ":" + v.text;
    return key;
  }

  void cite_rule(ProofNode& node, const PredicateDef& def, std::size_t index) {
    const Clause& c = *def.clauses[index];
    // Printed and located once per clause: many answers cite the same rule.
    auto cited = cited_.find(&c);
    if (cited == cited_.end()) {
      Citation citation;
      citation.rule = clause_to_string(c);
      const std::string where = sink_.location(c.span);  // file:line:col, or <builtin> when synthesized
      const std::size_t col = where.rfind(':');
      const std::size_t line = col == std::string::npos ? std::string::npos : where.rfind(':', col - 1);
      if (line != std::string::npos) {
        citation.file = where.substr(0, line);
        citation.line = std::atoi(where.c_str() + line + 1);
      }
      cited = cited_.emplace(&c, std::move(citation)).first;
    }
    node.rule = cited->second.rule;
    node.rule_index = static_cast<int>(index);
    if (cited->second.line) {
      node.rule_file = cited->second.file;
      node.rule_line = *cited->second.line;
    }
  }

  // Proves def(args) in `episode`; `depth` is the number of rules above it, counting its own.
  ProofNode prove(const PredicateDef& def, const std::vector<Value>& args, std::int64_t episode, int depth) {
    ProofNode node;
    node.kind = ProofNode::Kind::kRule;
    node.predicate = def.display();
    node.args = args;
    node.episode = def.episodic ? episode : 0;
    node.literal = atom_text(def.closure ? def.name + "+" : def.name, args);
    if (depth > options_.depth) {
      node.kind = ProofNode::Kind::kNotExpanded;
      unproven_ = false;
      return node;
    }
    const std::string key = cycle_key(def, args, node.episode);
    if (on_branch_.count(key)) {
      unproven_ = true;
      node.evidence.push_back({"circular", "already being proven above"});
      return node;
    }
    on_branch_.insert(key);
    bool proven = false;
    for (std::size_t i = 0; i < def.clauses.size() && !proven && status_; ++i) {
      const Clause& c = *def.clauses[i];
      Substitution bound;
      bool fits = true;
      std::vector<std::size_t> aggregates;
      for (std::size_t j = 0; j < c.head.args.size() && j < args.size() && fits; ++j) {
        const Expr& h = c.head.args[j];
        if (h.kind == ExprKind::kVar) {
          auto [it, fresh] = bound.emplace(h.name, args[j]);
          fits = fresh || same(it->second, args[j]);
        } else if (h.kind == ExprKind::kAggregate) {
          aggregates.push_back(j);
        } else {
          const std::vector<Type> types = def.types;
          fits = same(value_of(h, bound, j < types.size() ? types[j] : Type::kUnknown), args[j]);
        }
      }
      if (!fits) continue;
      if (c.head.episode) {
        Value e;
        e.kind = ValueKind::kEpisode;
        e.id = episode;
        bound[*c.head.episode] = e;
      }
      if (c.kind == ClauseKind::kFact) {
        node.kind = ProofNode::Kind::kFact;
        cite_rule(node, def, i);
        proven = true;
        break;
      }
      if (!aggregates.empty()) {
        proven = aggregate(def, i, bound, episode, depth, aggregates, args, node);
        continue;
      }
      ProofNode body;
      if (prove_body(c, bound, c.head.episode ? 0 : episode, depth, body)) {
        cite_rule(node, def, i);
        node.bindings = std::move(body.bindings);
        node.children = std::move(body.children);
        proven = true;
      }
    }
    on_branch_.erase(key);
    if (!proven && node.evidence.empty()) node.evidence.push_back({"no witness", "no rule body matched"});
    unproven_ = !proven;
    return node;
  }

  bool aggregate(const PredicateDef& def, std::size_t index, const Substitution& bound, std::int64_t episode,
                 int depth, const std::vector<std::size_t>& positions_of_aggregates,
                 const std::vector<Value>& args, ProofNode& node) {
    const Clause& c = *def.clauses[index];
    const Clause& named = normalized(c);
    Result<std::vector<Substitution>> rows =
        witnesses(named, bound, c.head.episode ? 0 : episode, options_.group_rows);
    if (!rows.is_ok()) {
      status_ = rows.status();
      return false;
    }
    if (rows->empty()) return false;
    node.kind = ProofNode::Kind::kAggregate;
    cite_rule(node, def, index);
    for (std::size_t j : positions_of_aggregates)
      node.evidence.push_back(
          {c.head.args[j].name + "(" + expr_to_string(c.head.args[j].args[0]) + ")",
           args[j].text + (rows->size() >= options_.group_rows
                               ? " (the first " + std::to_string(rows->size()) + " rows shown)"
                               : " over the rows below")});
    for (const Substitution& row : *rows) {
      ProofNode r;
      r.kind = ProofNode::Kind::kRule;
      r.predicate = def.display();
      r.literal = "row";
      r.rule_index = node.rule_index;
      r.rule = node.rule;
      r.rule_file = node.rule_file;
      r.rule_line = node.rule_line;
      ProofNode body;
      if (instantiate_body(named, row, depth, body)) {
        r.bindings = std::move(body.bindings);
        r.children = std::move(body.children);
      }
      node.children.push_back(std::move(r));
    }
    return true;
  }

  // find_witnesses (from the cache when many answers are explained), with tasks shown by their path.
  Result<std::vector<Substitution>> witnesses(const Clause& c, const Substitution& bound,
                                              std::int64_t episode, std::size_t limit) {
    std::optional<Result<std::vector<Substitution>>> cached;
    if (answers_ >= kCacheFromAnswers) cached = cache_.lookup(search_, c, bound, episode, limit);
    Result<std::vector<Substitution>> found =
        cached ? std::move(*cached) : find_witnesses(search_, c, bound, episode, limit);
    if (found.is_ok())
      for (Substitution& s : *found)
        for (auto& [name, v] : s) shown(v);
    return found;
  }

  void shown(Value& v) {
    if (v.kind == ValueKind::kTask) v.text = evidence_.task_path(v.id);
  }

  const Clause& normalized(const Clause& c) {
    auto it = normalized_.find(&c);
    if (it == normalized_.end()) it = normalized_.emplace(&c, name_anonymous_variables(c)).first;
    return it->second;
  }

  // One well-founded witness of c's body under `bound`: its bindings and one child per literal.
  bool prove_body(const Clause& c, const Substitution& bound, std::int64_t episode, int depth,
                  ProofNode& out) {
    const Clause& named = normalized(c);
    Result<std::vector<Substitution>> found = witnesses(named, bound, episode, options_.witnesses);
    if (!found.is_ok()) {
      status_ = found.status();
      return false;
    }
    for (const Substitution& w : *found) {
      ProofNode body;
      if (instantiate_body(named, w, depth, body)) {
        out = std::move(body);
        return true;
      }
      if (!status_) return false;
    }
    return false;
  }

  // The children of one witness; false when a derived literal of it has no well-founded proof (it is
  // circular, or its own bodies have no witness): then the caller tries the next witness.
  bool instantiate_body(const Clause& c, const Substitution& w, int depth, ProofNode& out) {
    for (const auto& [name, value] : w)
      if (name != kImplicitEpisode && name.rfind("_w", 0) != 0) out.bindings.emplace_back(name, value);
    auto implicit = w.find(kImplicitEpisode);
    const std::int64_t episode = implicit == w.end() ? 0 : implicit->second.id;
    for (const Literal& l : c.body) {
      unproven_ = false;
      ProofNode child = literal(l, w, episode, depth);
      if (unproven_) return false;
      out.children.push_back(std::move(child));
    }
    return true;
  }

  ProofNode literal(const Literal& l, const Substitution& w, std::int64_t episode, int depth) {
    ProofNode node;
    if (l.kind == LiteralKind::kCompare) {
      node.kind = ProofNode::Kind::kComparison;
      node.predicate = l.op;
      node.literal = rendered(l.lhs, w) + " " + l.op + " " + rendered(l.rhs, w);
      node.args = {value_of(l.lhs, w, Type::kUnknown), value_of(l.rhs, w, Type::kUnknown)};
      node.evidence.push_back({"compared", literal_to_string(l)});
      return node;
    }
    const Atom& a = l.atom;
    const std::vector<Type> types = positions(a);
    std::vector<Value> args;
    for (std::size_t i = 0; i < a.args.size(); ++i)
      args.push_back(value_of(a.args[i], w, i < types.size() ? types[i] : Type::kUnknown));
    std::int64_t ep = 0;
    if (a.episode) {
      auto it = w.find(*a.episode);
      ep = it == w.end() ? 0 : it->second.id;
    } else if (is_episodic(comp_.resolved, a)) {
      ep = episode;
    }
    const BuiltinInfo* builtin = find_builtin(a.pred, a.closure, a.args.size());
    if (l.kind == LiteralKind::kNegated) {
      node.kind = ProofNode::Kind::kNegation;
      node.predicate = PredicateDef::key_of(a.pred, a.closure, a.args.size());
      node.args = args;
      node.episode = ep;
      node.literal = "not " + a.display_name() + "(" + join_rendered(a, w) + ")";
      if (builtin && builtin->id == BuiltinId::kHolds && args.size() == 2 &&
          args[0].kind == ValueKind::kTerm && args[0].id != 0 && args[1].kind == ValueKind::kTime)
        node.evidence = evidence_.not_held(args[0].id, ep, args[1].id);
      else if (builtin)
        node.evidence.push_back({"no row", "no stored fact matches"});
      else
        node.evidence.push_back({"no rule", "no rule of " + a.display_name() + " derives it"});
      return node;
    }
    if (!builtin) {
      auto def = comp_.resolved.preds.find(PredicateDef::key_of(a.pred, a.closure, a.args.size()));
      if (def == comp_.resolved.preds.end()) return node;
      return prove(def->second, args, ep, depth + 1);
    }
    node.kind = ProofNode::Kind::kStored;
    node.predicate = builtin->name + "/" + std::to_string(a.args.size());
    node.args = args;
    node.episode = builtin->episodic ? ep : 0;
    node.literal = a.display_name() + "(" + join_rendered(a, w) + ")";
    stored_evidence(*builtin, a, args, w, ep, node);
    return node;
  }

  std::string join_rendered(const Atom& a, const Substitution& w) {
    std::string s;
    for (std::size_t i = 0; i < a.args.size(); ++i) s += (i ? ", " : "") + rendered(a.args[i], w);
    return s;
  }

  void stored_evidence(const BuiltinInfo& b, const Atom& a, const std::vector<Value>& args,
                       const Substitution& w, std::int64_t episode, ProofNode& node) {
    switch (b.id) {
      case BuiltinId::kDistance:
      case BuiltinId::kPositionX:
      case BuiltinId::kPositionY:
      case BuiltinId::kPositionZ:
      case BuiltinId::kYaw:
      case BuiltinId::kWithin:
        node.kind = ProofNode::Kind::kComputed;
        return;
      case BuiltinId::kHolds: {
        if (args.size() < 2) return;
        const Expr& occ = a.args[0];
        if (occ.kind == ExprKind::kCompound && occ.name == "TaskStatus" && occ.args.size() == 2) {
          Value task = value_of(occ.args[0], w, Type::kTask);
          Value status = value_of(occ.args[1], w, Type::kTerm);
          if (args[1].kind == ValueKind::kTime)
            node.evidence = evidence_.task_status(task.id, status.id, args[1].id);
        } else if (occ.kind == ExprKind::kCompound && occ.args.size() == 2 &&
                   value_of(occ.args[1], w, Type::kTerm).kind == ValueKind::kPose) {
          node.evidence.push_back({"pose", "the sample of " + rendered(occ.args[0], w) + " at " +
                                               args[1].text + ": " +
                                               value_of(occ.args[1], w, Type::kTerm).text});
        } else if (args[0].id != 0 && args[1].kind == ValueKind::kTime) {
          node.evidence = evidence_.held(args[0].id, episode, args[1].id, args[1].id + 1);
        } else if (args[0].id != 0 && a.args[1].kind == ExprKind::kCompound && a.args[1].args.size() == 2) {
          Value from = value_of(a.args[1].args[0], w, Type::kTime);
          Value to = value_of(a.args[1].args[1], w, Type::kTime);
          node.evidence =
              evidence_.held(args[0].id, episode, from.id, a.args[1].name == "During" ? to.id : from.id + 1);
        }
        break;
      }
      case BuiltinId::kOccurs:
        if (args.size() == 2 && args[0].id != 0)
          node.evidence = evidence_.occurred(args[0].id, episode, args[1].id);
        break;
      default:
        break;
    }
    // Each task and failure is described where it first appears in the explanation.
    for (const Value& v : args) {
      if (v.kind != ValueKind::kTask && v.kind != ValueKind::kFailure) continue;
      if (!described_.insert({v.kind, v.id}).second) continue;
      node.evidence.push_back(v.kind == ValueKind::kTask ? evidence_.task(v.id) : evidence_.failure(v.id));
    }
  }

  // From this many answers on, a rule body is run once for all of them (WitnessCache), up to
  // kCacheRows rows: compiling a witness query per answer costs more than the query itself.
  static constexpr std::size_t kCacheFromAnswers = 8;
  static constexpr std::size_t kCacheRows = 200'000;

  std::size_t answers_ = 1;
  WitnessCache cache_{kCacheRows};
  TermReader terms_;
  EvidenceReader evidence_;
  const Compilation& comp_;
  DiagnosticSink sink_;
  const WhyOptions& options_;
  WitnessSearch search_;
  std::set<std::string> on_branch_;
  std::set<std::pair<ValueKind, std::int64_t>> described_;
  std::map<const Clause*, Clause> normalized_;
  struct Citation {
    std::string rule;
    std::string file;
    std::optional<int> line;  // none: the location has no line (a synthesized clause)
  };
  std::map<const Clause*, Citation> cited_;
  bool unproven_ = false;  // set by prove(): the literal it was asked about has no proof
  Status status_;
};

}  // namespace

Result<std::vector<Explanation>> explain(QueryEngine& engine, store::Database& db, std::string_view program,
                                         std::string_view source_name, const RunOptions& run_options,
                                         const QueryResult& result, const WhyOptions& options) {
  std::vector<Explanation> out;
  std::vector<const std::vector<Value>*> asked;
  for (const auto& row : result.rows) {
    if (options.pattern) {
      Result<bool> m = matches_pattern(*options.pattern, row);
      if (!m.is_ok()) return m.status();
      if (!*m) continue;
    }
    asked.push_back(&row);
  }
  if (asked.empty()) return out;
  // The program checked again (no database needed) to read its rules, types and episodes.
  CompileInput in;
  // The rules as the engine parsed them (when they parsed cleanly): parsing the library again was a
  // fixed cost of every explanation run.
  in.parsed_rules = engine.parsed_rules();
  for (const QueryEngine::RuleText& r : engine.rule_texts())
    in.rules.push_back(NamedText{r.name, r.text, r.library});
  in.main = NamedText{std::string(source_name.empty() ? "<query>" : source_name), std::string(program)};
  in.print_predicate = run_options.predicate.value_or("");
  in.include_dirs = engine.include_dirs();
  in.prune_library = true;  // as the run that found the answers compiled it
  std::unique_ptr<Compilation> comp = compile(in, nullptr, nullptr);
  if (!comp->ok) return Status::invalid_argument("cannot explain: " + render_diagnostics(comp->diagnostics));
  // The evidence is read beside the engine's own session, on the same connection.
  std::unique_ptr<SqlSession> session;
  if (db.handle() != nullptr) {
    session = make_sqlite_reader_session(db.handle());
  } else {
    Result<std::unique_ptr<SqlSession>> pg = make_postgres_session(db.postgres_handle(), nullptr);
    if (!pg) return pg.status();
    session = std::move(*pg);
  }
  // SQLite: one read transaction for every witness query and evidence lookup, one snapshot of the
  // file while an import may write, and SQLite locks it once instead of once per statement.
  // PostgreSQL: each witness query is a run of the engine, in its own repeatable-read transaction, and
  // each evidence lookup a statement of its own; an episode is committed whole, so they agree unless
  // an episode is replaced while the answers are explained.
  const bool own_transaction = db.handle() != nullptr && sqlite3_get_autocommit(db.handle()) != 0;
  if (own_transaction) CRAMQ_RETURN_IF_ERROR(db.exec("BEGIN"));
  struct EndTransaction {
    store::Database& db;
    bool own;
    ~EndTransaction() {
      if (own && !db.exec("COMMIT")) (void)db.exec("ROLLBACK");
    }
  } end_transaction{db, own_transaction};
  Explainer explainer(engine, *session, *comp, rules_of(program, *comp), options);
  explainer.set_answers(asked.size());
  for (const std::vector<Value>* row : asked) {
    Explanation e;
    e.row = *row;
    const auto before = explainer.cost();
    e.proof = explainer.answer(*row);
    CRAMQ_RETURN_IF_ERROR(explainer.status());
    e.witness_queries = explainer.cost().first - before.first;
    e.vm_steps = explainer.cost().second - before.second;
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace cramq::datalog
