// Differential testing: random stratified programs over inline facts (recursion, mutual recursion,
// negation, aggregates, nested terms) are answered by the compiled SQL and by a naive bottom-up
// evaluator written here; the answers must be the same.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <random>
#include <set>

#include "ast.h"
#include "cramq/core/term.h"
#include "diagnostics.h"
#include "kitchen_db.h"
#include "lexer.h"
#include "parser.h"
#include "random_programs.h"

namespace cramq::datalog::testing {
namespace {

using Tuple = std::vector<std::string>;  // values by their rendered text
using Relation = std::set<Tuple>;

// --- the naive evaluator ---------------------------------------------------------------------------

struct Value {
  std::string text;
  std::string functor;
  std::vector<Value> args;
};

Value value_of(const Expr& e) {
  Value v;
  if (e.kind == ExprKind::kCompound) {
    v.functor = e.name;
    for (const Expr& a : e.args) v.args.push_back(value_of(a));
    std::vector<Term> ts;
    std::function<Term(const Expr&)> to = [&](const Expr& x) -> Term {
      if (x.kind == ExprKind::kCompound) {
        std::vector<Term> as;
        for (const Expr& a : x.args) as.push_back(to(a));
        return Term::compound(x.name, as);
      }
      return Term::atom(x.name);
    };
    v.text = to(e).to_string();
  } else {
    v.text = e.name;
  }
  return v;
}

class Naive {
 public:
  explicit Naive(const Program& p) : p_(p) {}

  std::map<std::string, Relation> run(const std::vector<std::vector<std::string>>& levels) {
    for (const Clause& c : p_.clauses)
      if (c.kind == ClauseKind::kFact) add(c.head.pred, fact_tuple(c.head));
    for (const auto& level : levels) {
      std::set<std::string> in_level(level.begin(), level.end());
      while (true) {
        bool changed = false;
        for (const Clause& c : p_.clauses) {
          if (c.kind != ClauseKind::kRule || !in_level.count(c.head.pred)) continue;
          for (const Tuple& t : eval_rule(c)) changed |= add(c.head.pred, t);
        }
        if (!changed) break;
      }
    }
    return rels_;
  }

 private:
  Tuple fact_tuple(const Atom& a) {
    Tuple t;
    for (const Expr& e : a.args) {
      Value v = value_of(e);
      values_[v.text] = v;
      t.push_back(v.text);
    }
    return t;
  }
  bool add(const std::string& pred, const Tuple& t) { return rels_[pred].insert(t).second; }

  using Env = std::map<std::string, std::string>;

  bool match(const Expr& e, const std::string& text, Env& env) {
    switch (e.kind) {
      case ExprKind::kAnon:
        return true;
      case ExprKind::kVar: {
        auto it = env.find(e.name);
        if (it != env.end()) return it->second == text;
        env[e.name] = text;
        return true;
      }
      case ExprKind::kCompound: {
        if (e.is_ground()) return value_of(e).text == text;
        const Value& v = values_.at(text);
        if (v.functor != e.name || v.args.size() != e.args.size()) return false;
        for (std::size_t i = 0; i < e.args.size(); ++i) {
          values_[v.args[i].text] = v.args[i];
          if (!match(e.args[i], v.args[i].text, env)) return false;
        }
        return true;
      }
      default:
        return value_of(e).text == text;
    }
  }

  void solve(const Clause& c, std::size_t i, Env& env, std::vector<Env>& out) {
    if (i == c.body.size()) {
      out.push_back(env);
      return;
    }
    const Literal& l = c.body[i];
    if (l.kind == LiteralKind::kAtom) {
      for (const Tuple& t : rels_[l.atom.pred]) {
        Env e = env;
        bool ok = true;
        for (std::size_t k = 0; k < t.size() && ok; ++k) ok = match(l.atom.args[k], t[k], e);
        if (ok) solve(c, i + 1, e, out);
      }
    } else if (l.kind == LiteralKind::kNegated) {
      bool found = false;
      for (const Tuple& t : rels_[l.atom.pred]) {
        Env e = env;
        bool ok = true;
        for (std::size_t k = 0; k < t.size() && ok; ++k) ok = match(l.atom.args[k], t[k], e);
        if (ok) {
          found = true;
          break;
        }
      }
      if (!found) solve(c, i + 1, env, out);
    } else {
      // Only `x != y` between bound variables is generated.
      if (env.at(l.lhs.name) != env.at(l.rhs.name)) solve(c, i + 1, env, out);
    }
  }

  std::vector<Tuple> eval_rule(const Clause& c) {
    std::vector<Env> envs;
    Env env;
    solve(c, 0, env, envs);
    bool aggregate = !c.head.args.empty() && c.head.args.back().kind == ExprKind::kAggregate;
    std::vector<Tuple> out;
    if (!aggregate) {
      for (const Env& e : envs) {
        Tuple t;
        for (const Expr& a : c.head.args)
          t.push_back(a.kind == ExprKind::kVar ? e.at(a.name) : value_of(a).text);
        out.push_back(t);
      }
      return out;
    }
    std::map<Tuple, std::set<std::string>> groups;
    for (const Env& e : envs) {
      Tuple key;
      for (std::size_t i = 0; i + 1 < c.head.args.size(); ++i) key.push_back(e.at(c.head.args[i].name));
      groups[key].insert(e.at(c.head.args.back().args[0].name));
    }
    for (auto& [key, vals] : groups) {
      Tuple t = key;
      t.push_back(std::to_string(vals.size()));
      out.push_back(t);
    }
    return out;
  }

  const Program& p_;
  std::map<std::string, Relation> rels_;
  std::map<std::string, Value> values_;
};

TEST(DifferentialTest, CompiledSqlAgreesWithANaiveEvaluatorOnRandomPrograms) {
  { FixtureDb db(fixture_db_path("differential")); }
  auto engine = open_engine(std::string(CRAMQ_BINARY_DIR) + "/test-dbs/differential.db");
  ASSERT_NE(engine, nullptr);
  int compared = 0, rows = 0, programs = 0;
  for (unsigned seed = 1; seed <= 1000; ++seed) {
    Generated g = Generator(seed).make();
    SourceSet sources;
    DiagnosticSink sink(sources);
    int src = sources.add("gen", g.text);
    Program parsed = parse(lex(src, sources.get(src).text, sink), sink);
    ASSERT_FALSE(sink.has_errors()) << g.text << render_diagnostics(sink.diagnostics());
    std::map<std::string, Relation> expected = Naive(parsed).run(g.levels);
    ++programs;
    for (const auto& level : g.levels) {
      for (const std::string& p : level) {
        RunOptions options;
        options.predicate = p;
        std::vector<Diagnostic> diags;
        auto result = engine->run(g.text, "gen.dl", options, &diags);
        ASSERT_TRUE(result.is_ok()) << "seed " << seed << "\n" << g.text << result.status().message();
        Relation actual;
        for (const auto& row : result->rows) {
          Tuple t;
          for (std::size_t i = 1; i < row.size(); ++i) t.push_back(row[i].text);
          actual.insert(t);
        }
        ASSERT_EQ(actual, expected[p]) << "seed " << seed << ", predicate " << p << "\n" << g.text;
        ++compared;
        rows += static_cast<int>(actual.size());
      }
    }
  }
  EXPECT_GT(compared, 4000);
  EXPECT_GT(rows, 4000);
  std::cout << programs << " programs, " << compared << " relations, " << rows << " rows compared\n";
}

}  // namespace
}  // namespace cramq::datalog::testing
