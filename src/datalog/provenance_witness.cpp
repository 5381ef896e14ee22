#include "provenance_witness.h"

#include "cramq/core/term.h"
#include "parser.h"

namespace cramq::datalog {

namespace {

// Pinned episodes are `_` variables: not answer columns, whose type (episode) would clash with the
// number they are compared with. The answer's first column says the episode anyway.
constexpr const char* kEpisodeVariable = "_why_episode";

void name_anonymous(Expr& e, int& next) {
  if (e.kind == ExprKind::kAnon) {
    e.kind = ExprKind::kVar;
    e.name = "_w" + std::to_string(++next);
  }
  for (Expr& a : e.args) name_anonymous(a, next);
}

// Renders the body of a witness query: known variables as constants where they have one, the others
// renamed `w_<name>` (so that `_name` variables are printed as columns too).
class BodyWriter {
 public:
  // `pin_episode`: the trace atoms of the body name a pinned episode variable instead of sharing the
  // implicit one (which a query cannot name).
  BodyWriter(const WitnessSearch& search, const Substitution& bound, bool pin_episode)
      : search_(search), bound_(bound), pin_episode_(pin_episode) {}

  std::string expr(const Expr& e) {
    switch (e.kind) {
      case ExprKind::kVar:
        return variable(e.name);
      case ExprKind::kAnon:
        return "_";
      case ExprKind::kCompound: {
        std::string s = e.name + "(";
        for (std::size_t i = 0; i < e.args.size(); ++i) s += (i ? ", " : "") + expr(e.args[i]);
        return s + ")";
      }
      case ExprKind::kArith:
        return "(" + expr(e.args[0]) + " " + std::string(1, e.op) + " " + expr(e.args[1]) + ")";
      default:
        return expr_to_string(e);
    }
  }

  std::string atom(const Atom& a) {
    std::string s = a.display_name();
    if (a.episode) {
      s += "@" + variable(*a.episode, /*keep=*/true);
    } else if (pin_episode_ && is_episodic(*search_.program, a)) {
      s += std::string("@") + kEpisodeVariable;
      uses_episode_ = true;
    }
    if (a.has_parens || !a.args.empty()) {
      s += "(";
      for (std::size_t i = 0; i < a.args.size(); ++i) s += (i ? ", " : "") + expr(a.args[i]);
      s += ")";
    }
    return s;
  }

  std::string literal(const Literal& l) {
    switch (l.kind) {
      case LiteralKind::kAtom:
        return atom(l.atom);
      case LiteralKind::kNegated:
        return "not " + atom(l.atom);
      case LiteralKind::kCompare:
        return expr(l.lhs) + " " + l.op + " " + expr(l.rhs);
    }
    return {};
  }

  bool uses_episode() const { return uses_episode_; }
  // Comparisons for known values that are not substituted (episodes), appended to the body.
  const std::vector<std::string>& pins() const { return pins_; }
  // Known variables without a constant: the witness rows are filtered by their raw value.
  const std::map<std::string, Value>& filters() const { return filters_; }

 private:
  std::string variable(const std::string& name, bool keep = false) {
    const std::string renamed = "w_" + name;
    auto it = bound_.find(name);
    if (it == bound_.end()) return renamed;
    const Value& v = it->second;
    if (v.kind == ValueKind::kEpisode) {
      const std::string pinned = "_w_" + name;
      if (pinned_.insert(name).second) pins_.push_back(pinned + " = " + std::to_string(v.id));
      return pinned;
    }
    if (!keep)
      if (std::optional<std::string> c = search_.terms->constant(v)) return *c;
    filters_[name] = v;
    return renamed;
  }

  const WitnessSearch& search_;
  const Substitution& bound_;
  const bool pin_episode_;
  bool uses_episode_ = false;
  std::set<std::string> pinned_;
  std::vector<std::string> pins_;
  std::map<std::string, Value> filters_;
};

bool same_value(const Value& a, const Value& b) {
  if (a.kind == ValueKind::kNumber || b.kind == ValueKind::kNumber) return a.number == b.number;
  if (a.id >= kProgramTermBase || b.id >= kProgramTermBase) return a.text == b.text;  // ids are per run
  return a.id == b.id;
}

}  // namespace

Clause name_anonymous_variables(const Clause& c) {
  Clause out = c;
  int next = 0;
  for (Literal& l : out.body)
    if (l.kind == LiteralKind::kAtom)
      for (Expr& a : l.atom.args) name_anonymous(a, next);
  return out;
}

bool is_episodic(const ResolvedProgram& program, const Atom& a) {
  if (const BuiltinInfo* b = find_builtin(a.pred, a.closure, a.args.size())) return b->episodic;
  auto it = program.preds.find(PredicateDef::key_of(a.pred, a.closure, a.args.size()));
  return it != program.preds.end() && it->second.episodic;
}

Result<std::vector<Substitution>> find_witnesses(const WitnessSearch& search, const Clause& c,
                                                 const Substitution& bound, std::int64_t episode,
                                                 std::size_t limit) {
  BodyWriter writer(search, bound, episode != 0);
  std::string body;
  for (const Literal& l : c.body) body += (body.empty() ? "" : ", ") + writer.literal(l);
  if (body.empty()) return std::vector<Substitution>{};
  for (const std::string& pin : writer.pins()) body += ", " + pin;
  if (writer.uses_episode()) body += std::string(", ") + kEpisodeVariable + " = " + std::to_string(episode);
  const std::string program = search.rules + "\n?- " + body + ".\n";
  RunOptions run;
  // Filtered rows may be thrown away, so more are asked for than are kept.
  run.limit = writer.filters().empty() ? limit : 0;
  std::vector<Diagnostic> diagnostics;
  Result<QueryResult> result = search.engine->run(program, "<why>", run, &diagnostics);
  if (!result.is_ok()) return result.status();
  ++search.queries;
  search.vm_steps += result->vm_steps;
  std::vector<Substitution> out;
  for (const std::vector<Value>& row : result->rows) {
    Substitution s = bound;
    for (std::size_t i = 1; i < row.size() && i < result->columns.size(); ++i) {
      const std::string& column = result->columns[i];
      if (column.rfind("w_", 0) == 0) s[column.substr(2)] = row[i];
    }
    // A body whose atoms all name their episode is not tied to one: its rows say episode 0.
    if (writer.uses_episode()) {
      Value e;
      e.kind = ValueKind::kEpisode;
      e.id = episode;
      s[kImplicitEpisode] = e;
    } else if (!row.empty() && row[0].kind == ValueKind::kEpisode && row[0].id != 0) {
      s[kImplicitEpisode] = row[0];
    }
    bool keep = true;
    for (const auto& [name, value] : writer.filters()) {
      auto it = s.find(name);
      keep = keep && it != s.end() && same_value(it->second, value);
    }
    if (!keep) continue;
    out.push_back(std::move(s));
    if (out.size() >= limit) break;
  }
  return out;
}

std::string WitnessCache::key(const Substitution& s, const std::vector<std::string>& names,
                              std::int64_t episode) {
  std::string k = std::to_string(episode);
  for (const std::string& name : names) {
    auto it = s.find(name);
    if (it == s.end()) return {};
    const Value& v = it->second;
    k += "|";
    if (v.kind == ValueKind::kNumber)
      k += "n" + format_float(v.number);
    else if (v.kind == ValueKind::kString || v.id >= kProgramTermBase)
      k += "s" + v.text;
    else
      k += "i" + std::to_string(v.id);
  }
  return k;
}

std::optional<Result<std::vector<Substitution>>> WitnessCache::lookup(const WitnessSearch& search,
                                                                      const Clause& c,
                                                                      const Substitution& bound,
                                                                      std::int64_t episode,
                                                                      std::size_t limit) {
  std::vector<std::string> names;
  std::string signature;
  for (const auto& [name, value] : bound) {
    names.push_back(name);
    signature += name + ",";
  }
  auto found = indexes_.find({&c, signature});
  if (found == indexes_.end()) {
    Index index;
    Result<std::vector<Substitution>> all = find_witnesses(search, c, Substitution{}, 0, max_rows_ + 1);
    if (!all.is_ok()) return all;
    index.usable = all->size() <= max_rows_;
    if (index.usable) {
      for (const Substitution& row : *all) index.episodic |= row.count(kImplicitEpisode) > 0;
      for (Substitution& row : *all) {
        auto e = row.find(kImplicitEpisode);
        const std::string k = key(row, names, index.episodic && e != row.end() ? e->second.id : 0);
        if (!k.empty()) index.rows[k].push_back(std::move(row));
      }
    }
    found = indexes_.emplace(std::make_pair(&c, signature), std::move(index)).first;
  }
  const Index& index = found->second;
  if (!index.usable) return std::nullopt;
  std::vector<Substitution> out;
  auto rows = index.rows.find(key(bound, names, index.episodic ? episode : 0));
  if (rows != index.rows.end())
    for (std::size_t i = 0; i < rows->second.size() && i < limit; ++i) out.push_back(rows->second[i]);
  return Result<std::vector<Substitution>>(std::move(out));
}

}  // namespace cramq::datalog
