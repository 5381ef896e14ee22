#include "parser.h"

#include <algorithm>

#include "cramq/core/quote.h"
#include "cramq/core/term.h"
#include "cramq/core/time.h"

namespace cramq::datalog {

bool Expr::is_ground() const {
  switch (kind) {
    case ExprKind::kVar:
    case ExprKind::kAnon:
    case ExprKind::kAggregate:
      return false;
    case ExprKind::kCompound:
    case ExprKind::kArith:
      for (const Expr& a : args)
        if (!a.is_ground()) return false;
      return true;
    default:
      return true;
  }
}

namespace {

struct SyntaxError {};

bool is_compare(TokenKind k) {
  return k == TokenKind::kEq || k == TokenKind::kNe || k == TokenKind::kLt || k == TokenKind::kLe ||
         k == TokenKind::kGt || k == TokenKind::kGe;
}

const char* compare_text(TokenKind k) {
  switch (k) {
    case TokenKind::kEq:
      return "=";
    case TokenKind::kNe:
      return "!=";
    case TokenKind::kLt:
      return "<";
    case TokenKind::kLe:
      return "<=";
    case TokenKind::kGt:
      return ">";
    case TokenKind::kGe:
      return ">=";
    default:
      return "?";
  }
}

bool is_aggregate_name(const std::string& s) {
  return s == "count" || s == "sum" || s == "min" || s == "max" || s == "avg" || s == "median";
}

Span join(Span a, Span b) {
  return Span{a.source, a.begin, std::max(a.end, b.end)};
}

class Parser {
 public:
  Parser(const std::vector<Token>& tokens, DiagnosticSink& sink) : t_(tokens), sink_(sink) {}

  Program program() {
    Program p;
    while (peek().kind != TokenKind::kEnd) {
      std::size_t start = pos_;
      try {
        statement(p);
      } catch (const SyntaxError&) {
        recover();
      }
      if (pos_ == start) ++pos_;  // never loop without progress
    }
    return p;
  }

  std::optional<Expr> constant() {
    try {
      Expr e = expr(false);
      if (peek().kind != TokenKind::kEnd) fail(peek(), "expected the end of the field");
      if (!e.is_ground() || e.kind == ExprKind::kArith) {
        sink_.error("E010", e.span, "a fact field must be a constant term");
        return std::nullopt;
      }
      return e;
    } catch (const SyntaxError&) {
      return std::nullopt;
    }
  }

 private:
  const Token& peek(std::size_t k = 0) const { return t_[std::min(pos_ + k, t_.size() - 1)]; }
  const Token& next() {
    const Token& tok = t_[pos_];
    if (pos_ + 1 < t_.size()) ++pos_;
    return tok;
  }
  bool accept(TokenKind k) {
    if (peek().kind != k) return false;
    next();
    return true;
  }
  [[noreturn]] void fail(const Token& at, const std::string& message) {
    sink_.error("E010", at.span, message);
    throw SyntaxError{};
  }
  const Token& expect(TokenKind k, const char* what) {
    if (peek().kind != k) {
      fail(peek(), std::string("expected ") + what + ", found " + describe(peek()));
    }
    return next();
  }
  // The `.` that ends a clause; the program's last clause may leave it out (`-e 'UnachievedGoalError'`),
  // as nothing can follow it. Returns the token that ends the clause.
  const Token& clause_end(const char* what) {
    if (peek().kind == TokenKind::kEnd && pos_ > 0) return t_[pos_ - 1];
    return expect(TokenKind::kDot, what);
  }
  static std::string describe(const Token& t) {
    if (t.kind == TokenKind::kEnd) return "end of input";
    if (!t.text.empty()) return "`" + t.text + "`";
    return token_kind_name(t.kind);
  }
  void recover() {
    while (peek().kind != TokenKind::kEnd && peek().kind != TokenKind::kDot) next();
    accept(TokenKind::kDot);
  }

  void statement(Program& p) {
    const Token& first = peek();
    if (first.kind == TokenKind::kLower && first.text == "include" && peek(1).kind == TokenKind::kString) {
      next();
      const Token& name = next();
      Include inc{name.text, join(first.span, name.span)};
      expect(TokenKind::kDot, "`.` after the include");
      p.includes.push_back(std::move(inc));
      return;
    }
    Clause c;
    c.doc = first.doc;
    if (accept(TokenKind::kQuery)) {
      c.kind = ClauseKind::kQuery;
      c.body = body();
      const Token& dot = clause_end("`.` at the end of the query");
      c.span = join(first.span, dot.span);
      p.clauses.push_back(std::move(c));
      return;
    }
    std::vector<Literal> lits = body();
    if (peek().kind == TokenKind::kIf) {
      const Token& arrow = next();
      if (lits.size() != 1 || lits[0].kind != LiteralKind::kAtom) {
        sink_.error("E011", lits.empty() ? arrow.span : join(lits.front().span, lits.back().span),
                    "a rule head must be one atom");
        throw SyntaxError{};
      }
      c.kind = ClauseKind::kRule;
      c.head = std::move(lits[0].atom);
      c.body = body();
      const Token& dot = clause_end("`,` or `.` after the rule body");
      c.span = join(first.span, dot.span);
      p.clauses.push_back(std::move(c));
      return;
    }
    const Token& dot = clause_end("`:-`, `,` or `.`");
    c.span = join(first.span, dot.span);
    bool single_atom = lits.size() == 1 && lits[0].kind == LiteralKind::kAtom;
    bool ground = single_atom && !lits[0].atom.episode;
    if (single_atom)
      for (const Expr& a : lits[0].atom.args)
        if (!a.is_ground() || a.kind == ExprKind::kArith) ground = false;
    if (single_atom && ground) {
      // A ground atom is a fact; the resolver turns it into a query when it names a built-in or
      // when it is a bare name of a predicate with arguments (`UnachievedGoalError.`).
      c.kind = ClauseKind::kFact;
      c.head = lits[0].atom;
      c.body = std::move(lits);
    } else {
      c.kind = ClauseKind::kQuery;
      c.body = std::move(lits);
    }
    p.clauses.push_back(std::move(c));
  }

  std::vector<Literal> body() {
    std::vector<Literal> out;
    out.push_back(literal());
    while (accept(TokenKind::kComma)) out.push_back(literal());
    return out;
  }

  bool atom_ahead() const {
    if (peek().kind != TokenKind::kUpper) return false;
    TokenKind k1 = peek(1).kind;
    if (k1 == TokenKind::kLParen || k1 == TokenKind::kAt) return true;
    if (k1 == TokenKind::kPlus && peek(1).span.begin == peek().span.end &&
        (peek(2).kind == TokenKind::kLParen || peek(2).kind == TokenKind::kAt))
      return true;
    return !is_compare(k1) && k1 != TokenKind::kPlus && k1 != TokenKind::kMinus && k1 != TokenKind::kStar &&
           k1 != TokenKind::kSlash;
  }

  Literal literal() {
    Literal l;
    const Token& first = peek();
    bool negated = false;
    if (first.kind == TokenKind::kNot ||
        (first.kind == TokenKind::kLower && first.text == "not" && peek(1).kind == TokenKind::kUpper)) {
      next();
      negated = true;
      if (!atom_ahead()) fail(peek(), "expected an atom after `not`, found " + describe(peek()));
    }
    if (atom_ahead()) {
      Atom a = atom();
      if (!negated && is_compare(peek().kind)) {
        // `F(x) = y`: the "atom" was a term.
        if (a.closure || a.episode) fail(peek(), "a closure or episode atom cannot be compared");
        Expr lhs;
        lhs.kind = a.has_parens ? ExprKind::kCompound : ExprKind::kSymbol;
        lhs.name = a.pred;
        lhs.args = std::move(a.args);
        lhs.span = a.span;
        return comparison(std::move(lhs));
      }
      l.kind = negated ? LiteralKind::kNegated : LiteralKind::kAtom;
      l.span = join(first.span, a.span);
      l.atom = std::move(a);
      return l;
    }
    if (negated) fail(peek(), "expected an atom after `not`");
    Expr lhs = expr(false);
    if (!is_compare(peek().kind)) {
      fail(peek(), "expected a comparison (`=`, `!=`, `<`, ...) after " + expr_to_string(lhs) + ", found " +
                       describe(peek()));
    }
    return comparison(std::move(lhs));
  }

  Literal comparison(Expr lhs) {
    Literal l;
    l.kind = LiteralKind::kCompare;
    l.op = compare_text(next().kind);
    l.lhs = std::move(lhs);
    l.rhs = expr(false);
    l.span = join(l.lhs.span, l.rhs.span);
    return l;
  }

  Atom atom() {
    Atom a;
    const Token& name = expect(TokenKind::kUpper, "a predicate name");
    a.pred = name.text;
    a.name_span = name.span;
    a.span = name.span;
    if (peek().kind == TokenKind::kPlus && peek().span.begin == name.span.end) {
      a.closure = true;
      a.name_span = join(name.span, next().span);
      a.span = a.name_span;
    }
    if (accept(TokenKind::kAt)) {
      const Token& ev = expect(TokenKind::kLower, "an episode variable after `@`");
      a.episode = ev.text;
      a.episode_span = ev.span;
      a.span = join(a.span, ev.span);
    }
    if (accept(TokenKind::kLParen)) {
      a.has_parens = true;
      if (peek().kind != TokenKind::kRParen) {
        a.args.push_back(expr(true));
        while (accept(TokenKind::kComma)) a.args.push_back(expr(true));
      }
      const Token& close = expect(TokenKind::kRParen, "`,` or `)`");
      a.span = join(a.span, close.span);
    }
    return a;
  }

  Expr expr(bool allow_aggregate) {
    Expr lhs = term(allow_aggregate);
    while (peek().kind == TokenKind::kPlus || peek().kind == TokenKind::kMinus) {
      char op = next().kind == TokenKind::kPlus ? '+' : '-';
      Expr rhs = term(false);
      lhs = arith(op, std::move(lhs), std::move(rhs));
    }
    return lhs;
  }
  Expr term(bool allow_aggregate) {
    Expr lhs = factor(allow_aggregate);
    while (peek().kind == TokenKind::kStar || peek().kind == TokenKind::kSlash) {
      char op = next().kind == TokenKind::kStar ? '*' : '/';
      Expr rhs = factor(false);
      lhs = arith(op, std::move(lhs), std::move(rhs));
    }
    return lhs;
  }
  // How deeply the lowered SQL of an arithmetic tree nests: a parenthesis per operator, and a division
  // two (`CAST(a AS REAL) / NULLIF(b, 0)`). Every tree built here was bounded when it was built, so
  // this recursion is bounded too.
  static int arith_depth(const Expr& e) {
    if (e.kind != ExprKind::kArith) return 0;
    int depth = 0;
    for (const Expr& a : e.args) depth = std::max(depth, arith_depth(a));
    return depth + (e.op == '/' ? 2 : 1);
  }
  // Arithmetic at most kMaxArithmeticDepth deep as arith_depth counts it (#14 item 19): SQLite's parser
  // refuses the lowered SQL from about 30 nested parentheses (`parser stack overflow`), and every pass
  // after this one recurses over the tree (20,000 chained `+` overflowed the stack).
  Expr arith(char op, Expr a, Expr b) {
    Expr e;
    e.kind = ExprKind::kArith;
    e.op = op;
    e.span = join(a.span, b.span);
    e.args.push_back(std::move(a));
    e.args.push_back(std::move(b));
    if (arith_depth(e) > kMaxArithmeticDepth) {
      sink_.error("E013", e.args[1].span, "arithmetic nested too deeply",
                  {"an expression takes at most " + std::to_string(kMaxArithmeticDepth) +
                   " operators in a row, chained or nested (a division counts two); compute part of it in "
                   "a rule of its own"});
      throw SyntaxError{};
    }
    return e;
  }
  // Every nesting of terms, parentheses and unary minus passes through here once, so the depth
  // bounds the parser's recursion (and that of every pass after it) before the stack runs out (#14 item 2).
  Expr factor(bool allow_aggregate) {
    const Token& tok = peek();
    if (depth_ >= kMaxNesting) {
      sink_.error("E013", tok.span, "nested too deeply",
                  {"terms and parentheses nest at most " + std::to_string(kMaxNesting) + " levels"});
      throw SyntaxError{};
    }
    ++depth_;
    struct Leave {
      int& depth;
      ~Leave() { --depth; }
    } leave{depth_};
    if (tok.kind == TokenKind::kMinus) {
      next();
      Expr inner = factor(false);
      if (inner.kind == ExprKind::kInt || inner.kind == ExprKind::kFloat || inner.kind == ExprKind::kTime) {
        inner.ival = -inner.ival;
        inner.fval = -inner.fval;
        inner.span = join(tok.span, inner.span);
        return inner;
      }
      Expr zero;
      zero.kind = ExprKind::kInt;
      zero.span = tok.span;
      return arith('-', std::move(zero), std::move(inner));
    }
    return primary(allow_aggregate);
  }
  Expr primary(bool allow_aggregate) {
    const Token& tok = next();
    Expr e;
    e.span = tok.span;
    switch (tok.kind) {
      case TokenKind::kLower:
        if (peek().kind == TokenKind::kLParen && is_aggregate_name(tok.text)) {
          if (!allow_aggregate) {
            sink_.error("E012", tok.span,
                        "aggregate `" + tok.text + "` is only allowed as a rule head argument",
                        {"write the aggregate in the head: `Count(g, count(x)) :- ...`"});
          }
          next();
          e.kind = ExprKind::kAggregate;
          e.name = tok.text;
          e.args.push_back(expr(false));
          const Token& close = expect(TokenKind::kRParen, "`)` after the aggregated variable");
          e.span = join(tok.span, close.span);
          return e;
        }
        if (peek().kind == TokenKind::kLParen) {
          fail(tok, "`" + tok.text +
                        "(` : predicates and functors are Capitalized (lowercase names are variables)");
        }
        e.kind = ExprKind::kVar;
        e.name = tok.text;
        return e;
      case TokenKind::kAnon:
        e.kind = ExprKind::kAnon;
        return e;
      case TokenKind::kInt:
        e.kind = ExprKind::kInt;
        e.ival = tok.ival;
        e.fval = tok.fval;
        return e;
      case TokenKind::kFloat:
        e.kind = ExprKind::kFloat;
        e.fval = tok.fval;
        return e;
      case TokenKind::kTime:
        e.kind = ExprKind::kTime;
        e.ival = tok.ival;
        e.fval = static_cast<double>(tok.ival);
        return e;
      case TokenKind::kWallTime:
        e.kind = ExprKind::kWallTime;
        e.ival = tok.ival;
        e.fval = static_cast<double>(tok.ival);
        return e;
      case TokenKind::kString:
        e.kind = ExprKind::kString;
        e.name = tok.text;
        return e;
      case TokenKind::kUpper:
        e.name = tok.text;
        if (accept(TokenKind::kLParen)) {
          e.kind = ExprKind::kCompound;
          if (peek().kind != TokenKind::kRParen) {
            e.args.push_back(expr(false));
            while (accept(TokenKind::kComma)) e.args.push_back(expr(false));
          }
          const Token& close = expect(TokenKind::kRParen, "`,` or `)`");
          e.span = join(tok.span, close.span);
          return e;
        }
        e.kind = ExprKind::kSymbol;
        return e;
      case TokenKind::kLParen: {
        Expr inner = expr(false);
        expect(TokenKind::kRParen, "`)`");
        return inner;
      }
      default:
        fail(tok, "expected a term, found " + describe(tok));
    }
  }

  // Room for a pattern of any term a log can hold (log-format.md: depth <= 256), inside an atom.
  static constexpr int kMaxNesting = 300;
  static constexpr int kMaxArithmeticDepth = 24;

  const std::vector<Token>& t_;
  DiagnosticSink& sink_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace

Program parse(const std::vector<Token>& tokens, DiagnosticSink& sink) {
  return Parser(tokens, sink).program();
}

std::optional<Expr> parse_constant(const std::vector<Token>& tokens, DiagnosticSink& sink) {
  return Parser(tokens, sink).constant();
}

std::string expr_to_string(const Expr& e) {
  switch (e.kind) {
    case ExprKind::kVar:
      return e.name;
    case ExprKind::kAnon:
      return "_";
    case ExprKind::kSymbol:
      return quote_atom(e.name);
    case ExprKind::kInt:
      return std::to_string(e.ival);
    case ExprKind::kFloat:
      return format_float(e.fval);
    case ExprKind::kTime:
      return std::to_string(e.ival) + "ns";
    case ExprKind::kWallTime:
      return format_wall_time(e.ival);
    case ExprKind::kString:
      return quote_string(e.name);
    case ExprKind::kCompound: {
      std::string s = quote_atom(e.name) + "(";
      for (std::size_t i = 0; i < e.args.size(); ++i) s += (i ? ", " : "") + expr_to_string(e.args[i]);
      return s + ")";
    }
    case ExprKind::kArith:
      return "(" + expr_to_string(e.args[0]) + " " + std::string(1, e.op) + " " + expr_to_string(e.args[1]) +
             ")";
    case ExprKind::kAggregate:
      return e.name + "(" + expr_to_string(e.args[0]) + ")";
  }
  return "?";
}

std::string atom_to_string(const Atom& a) {
  std::string s = a.display_name();
  if (a.episode) s += "@" + *a.episode;
  if (a.has_parens || !a.args.empty()) {
    s += "(";
    for (std::size_t i = 0; i < a.args.size(); ++i) s += (i ? ", " : "") + expr_to_string(a.args[i]);
    s += ")";
  }
  return s;
}

std::string literal_to_string(const Literal& l) {
  switch (l.kind) {
    case LiteralKind::kAtom:
      return atom_to_string(l.atom);
    case LiteralKind::kNegated:
      return "not " + atom_to_string(l.atom);
    case LiteralKind::kCompare:
      return expr_to_string(l.lhs) + " " + l.op + " " + expr_to_string(l.rhs);
  }
  return "?";
}

std::string clause_to_string(const Clause& c) {
  std::string body;
  for (std::size_t i = 0; i < c.body.size(); ++i) body += (i ? ", " : "") + literal_to_string(c.body[i]);
  switch (c.kind) {
    case ClauseKind::kFact:
      return atom_to_string(c.head) + ".";
    case ClauseKind::kQuery:
      return "?- " + body + ".";
    case ClauseKind::kRule:
      return atom_to_string(c.head) + " :- " + body + ".";
  }
  return "?";
}

std::string dump_program(const Program& p) {
  std::string s;
  for (const Include& inc : p.includes) s += "include " + quote_string(inc.name) + ".\n";
  for (const Clause& c : p.clauses) s += clause_to_string(c) + "\n";
  return s;
}

}  // namespace cramq::datalog
