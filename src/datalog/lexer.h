// Pass 1, lex: program text -> tokens. Unicode operators of the paper (∧ ¬ ⇔) lex to their ASCII
// equivalents. Bad characters become diagnostics and are skipped, so lexing always finishes.
#pragma once

#include <string>
#include <vector>

#include "ast.h"
#include "diagnostics.h"

namespace cramq::datalog {

enum class TokenKind {
  kEnd,
  kUpper,  // Capitalized identifier, or a quoted atom `'move-base'` (then `quoted` is set)
  kLower,  // lowercase identifier (a variable, `not`, `include`, aggregate names)
  kAnon,   // _
  kInt,
  kFloat,
  kTime,      // number with a unit; ival in ns
  kWallTime,  // ISO 8601 date and time, `2026-12-17T14:03:07.25Z`; ival in ns since the Unix epoch
  kString,    // text is the unescaped contents
  kLParen,
  kRParen,
  kLBrace,
  kRBrace,
  kComma,
  kDot,
  kIf,     // :- or ⇔
  kQuery,  // ?-
  kNot,    // ¬ (the word `not` stays kLower and the parser decides)
  kPlus,
  kMinus,
  kStar,
  kSlash,
  kAt,
  kEq,
  kNe,
  kLt,
  kLe,
  kGt,
  kGe,
};

struct Token {
  TokenKind kind = TokenKind::kEnd;
  Span span;
  std::string text;
  std::int64_t ival = 0;
  double fval = 0.0;
  std::string doc;      // `%` / `//` comment lines directly above this token
  bool quoted = false;  // a kUpper written as a quoted atom (`'move-base'`); text is the unescaped name
};

std::vector<Token> lex(int source, const std::string& text, DiagnosticSink& sink);
const char* token_kind_name(TokenKind kind);
std::string dump_tokens(const std::vector<Token>& tokens);

}  // namespace cramq::datalog
