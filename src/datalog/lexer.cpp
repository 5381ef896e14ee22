#include "lexer.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "cramq/core/quote.h"
#include "cramq/core/time.h"

namespace cramq::datalog {

namespace {

bool is_ident_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}
bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

struct QuotedText {
  std::string value;
  std::size_t end = 0;  // one past the closing quote, or where the scan stopped
  bool closed = false;
};

// Strings and quoted atoms share their escapes (`\n`, `\t`, `\x` for any other x) and end at their
// quote on the same line; a quoted atom also takes a doubled quote (`''`) for itself, as in Prolog.
QuotedText scan_quoted(std::string_view text, std::size_t open, char quote) {
  QuotedText q;
  const std::size_t n = text.size();
  std::size_t e = open + 1;
  while (e < n) {
    char d = text[e];
    if (quote == '\'' && d == '\'' && e + 1 < n && text[e + 1] == '\'') {
      q.value += '\'';
      e += 2;
      continue;
    }
    if (d == quote) {
      q.closed = true;
      ++e;
      break;
    }
    if (d == '\n') break;
    if (d == '\\' && e + 1 < n) {
      char x = text[e + 1];
      q.value += x == 'n' ? '\n' : x == 't' ? '\t' : x;
      e += 2;
      continue;
    }
    q.value += d;
    ++e;
  }
  q.end = e;
  return q;
}

}  // namespace

const char* token_kind_name(TokenKind kind) {
  switch (kind) {
    case TokenKind::kEnd:
      return "end of input";
    case TokenKind::kUpper:
      return "name";
    case TokenKind::kLower:
      return "variable";
    case TokenKind::kAnon:
      return "`_`";
    case TokenKind::kInt:
      return "integer";
    case TokenKind::kFloat:
      return "number";
    case TokenKind::kTime:
      return "time";
    case TokenKind::kWallTime:
      return "wall-clock time";
    case TokenKind::kString:
      return "string";
    case TokenKind::kLParen:
      return "`(`";
    case TokenKind::kRParen:
      return "`)`";
    case TokenKind::kLBrace:
      return "`{`";
    case TokenKind::kRBrace:
      return "`}`";
    case TokenKind::kComma:
      return "`,`";
    case TokenKind::kDot:
      return "`.`";
    case TokenKind::kIf:
      return "`:-`";
    case TokenKind::kQuery:
      return "`?-`";
    case TokenKind::kNot:
      return "`not`";
    case TokenKind::kPlus:
      return "`+`";
    case TokenKind::kMinus:
      return "`-`";
    case TokenKind::kStar:
      return "`*`";
    case TokenKind::kSlash:
      return "`/`";
    case TokenKind::kAt:
      return "`@`";
    case TokenKind::kEq:
      return "`=`";
    case TokenKind::kNe:
      return "`!=`";
    case TokenKind::kLt:
      return "`<`";
    case TokenKind::kLe:
      return "`<=`";
    case TokenKind::kGt:
      return "`>`";
    case TokenKind::kGe:
      return "`>=`";
  }
  return "token";
}

std::vector<Token> lex(int source, const std::string& text, DiagnosticSink& sink) {
  std::vector<Token> out;
  std::size_t i = 0;
  const std::size_t n = text.size();
  std::string pending_doc;
  bool doc_adjacent = false;  // the pending doc comment ended on the previous line
  auto span = [&](std::size_t b, std::size_t e) {
    return Span{source, static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(e)};
  };
  auto push = [&](TokenKind k, std::size_t b, std::size_t e, std::string t = {}) -> Token& {
    Token tok;
    tok.kind = k;
    tok.span = span(b, e);
    tok.text = std::move(t);
    if (doc_adjacent) tok.doc = pending_doc;
    pending_doc.clear();
    doc_adjacent = false;
    out.push_back(std::move(tok));
    return out.back();
  };
  while (i < n) {
    char c = text[i];
    if (c == '\n') {
      ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
      continue;
    }
    if (c == '%' || (c == '/' && i + 1 < n && text[i + 1] == '/')) {
      std::size_t b = i + (c == '%' ? 1 : 2);
      std::size_t e = text.find('\n', i);
      if (e == std::string::npos) e = n;
      std::string line = text.substr(b, e - b);
      while (!line.empty() && (line.front() == ' ' || line.front() == '%' || line.front() == '/'))
        line.erase(line.begin());
      if (!doc_adjacent) pending_doc.clear();
      if (!pending_doc.empty()) pending_doc += ' ';
      pending_doc += line;
      doc_adjacent = true;
      i = e;
      // A blank line between a comment and a clause detaches the comment.
      std::size_t j = i + 1;
      while (j < n && (text[j] == ' ' || text[j] == '\t' || text[j] == '\r')) ++j;
      if (j < n && text[j] == '\n') doc_adjacent = false;
      continue;
    }
    std::size_t b = i;
    unsigned char uc = static_cast<unsigned char>(c);
    if (uc >= 0x80) {
      // UTF-8 operators of the paper.
      if (text.compare(i, 3, "\xE2\x88\xA7") == 0) {  // ∧
        push(TokenKind::kComma, b, i + 3);
        i += 3;
        continue;
      }
      if (text.compare(i, 2, "\xC2\xAC") == 0) {  // ¬
        push(TokenKind::kNot, b, i + 2);
        i += 2;
        continue;
      }
      if (text.compare(i, 3, "\xE2\x87\x94") == 0 || text.compare(i, 3, "\xE2\x86\x90") == 0) {  // ⇔ ←
        push(TokenKind::kIf, b, i + 3);
        i += 3;
        continue;
      }
      if (text.compare(i, 3, "\xE2\x89\xA0") == 0) {  // ≠
        push(TokenKind::kNe, b, i + 3);
        i += 3;
        continue;
      }
      if (text.compare(i, 3, "\xE2\x89\xA4") == 0) {  // ≤
        push(TokenKind::kLe, b, i + 3);
        i += 3;
        continue;
      }
      if (text.compare(i, 3, "\xE2\x89\xA5") == 0) {  // ≥
        push(TokenKind::kGe, b, i + 3);
        i += 3;
        continue;
      }
      std::size_t e = i + 1;
      while (e < n && (static_cast<unsigned char>(text[e]) & 0xC0) == 0x80) ++e;
      sink.error("E001", span(b, e), "unexpected character `" + text.substr(b, e - b) + "`");
      i = e;
      continue;
    }
    if (c == '_' && (i + 1 >= n || !is_ident_char(text[i + 1]))) {
      push(TokenKind::kAnon, b, i + 1, "_");
      ++i;
      continue;
    }
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_') {
      std::size_t e = i;
      while (e < n && is_ident_char(text[e])) ++e;
      std::string word = text.substr(b, e - b);
      bool upper = c >= 'A' && c <= 'Z';
      push(upper ? TokenKind::kUpper : TokenKind::kLower, b, e, word);
      i = e;
      continue;
    }
    // Before numbers: `2026-12-17T...` would otherwise lex as the arithmetic 2026 - 12 - 17...
    if (is_digit(c) && starts_wall_time(std::string_view(text).substr(i))) {
      WallTimeLiteral w = parse_wall_time(std::string_view(text).substr(i));
      const std::size_t e = i + w.length;
      Token& t = push(TokenKind::kWallTime, b, e, text.substr(b, e - b));
      t.ival = w.unix_ns;
      if (!w.error.empty())
        sink.error("E002", span(b + w.error_begin, b + w.error_end),
                   "bad wall-clock time `" + text.substr(b, e - b) + "`: " + w.error,
                   {"wall-clock times are ISO 8601: `2026-12-17T14:03:07.25Z`, or with an offset "
                    "`2026-12-17T15:03:07+01:00`"});
      i = e;
      continue;
    }
    if (is_digit(c)) {
      std::size_t e = i;
      while (e < n && is_digit(text[e])) ++e;
      bool is_float = false;
      if (e + 1 < n && text[e] == '.' && is_digit(text[e + 1])) {
        is_float = true;
        ++e;
        while (e < n && is_digit(text[e])) ++e;
      }
      if (e < n && (text[e] == 'e' || text[e] == 'E') && e + 1 < n &&
          (is_digit(text[e + 1]) ||
           ((text[e + 1] == '-' || text[e + 1] == '+') && e + 2 < n && is_digit(text[e + 2])))) {
        is_float = true;
        e += 2;
        while (e < n && is_digit(text[e])) ++e;
      }
      std::string num = text.substr(b, e - b);
      std::size_t u = e;
      while (u < n && ((text[u] >= 'a' && text[u] <= 'z') || (text[u] >= 'A' && text[u] <= 'Z'))) ++u;
      std::string unit = text.substr(e, u - e);
      if (!unit.empty()) {
        double scale = 0;
        if (unit == "ns")
          scale = 1;
        else if (unit == "us")
          scale = 1e3;
        else if (unit == "ms")
          scale = 1e6;
        else if (unit == "s")
          scale = 1e9;
        else if (unit == "min")
          scale = 60e9;
        else if (unit == "h")
          scale = 3600e9;
        if (scale == 0) {
          sink.error("E002", span(e, u), "unknown time unit `" + unit + "`",
                     {"time units are ns, us, ms, s, min, h"});
          i = u;
          continue;
        }
        double v = std::strtod(num.c_str(), nullptr) * scale;
        Token& t = push(TokenKind::kTime, b, u, text.substr(b, u - b));
        if (!(std::fabs(v) < 9.2e18)) {
          sink.error("E002", span(b, u), "time literal out of range");
          v = 0;
        }
        t.ival = static_cast<std::int64_t>(std::llround(v));
        i = u;
        continue;
      }
      if (is_float) {
        Token& t = push(TokenKind::kFloat, b, e, num);
        t.fval = std::strtod(num.c_str(), nullptr);
      } else {
        errno = 0;
        long long v = std::strtoll(num.c_str(), nullptr, 10);
        if (errno == ERANGE) sink.error("E002", span(b, e), "integer literal out of range");
        Token& t = push(TokenKind::kInt, b, e, num);
        t.ival = v;
        t.fval = static_cast<double>(v);
      }
      i = e;
      continue;
    }
    if (c == '\'') {
      // A quoted atom, as in Prolog: `'navigate'`, `'Cup #1'`, with the escapes of strings plus `\'`
      // and a doubled `''`. It is the same token as a Capitalized name, so it stands wherever a name
      // can; `'Cup1'` and `Cup1` are one atom.
      QuotedText q = scan_quoted(text, i, '\'');
      if (!q.closed) {
        sink.error("E003", span(b, q.end), "unterminated quoted atom",
                   {"a quoted atom ends with `'` on the same line"});
      }
      std::size_t e = q.end;
      std::string value = std::move(q.value);
      push(TokenKind::kUpper, b, e, value).quoted = true;
      i = e;
      continue;
    }
    if (c == '"') {
      QuotedText q = scan_quoted(text, i, '"');
      if (!q.closed) sink.error("E003", span(b, q.end), "unterminated string");
      std::size_t e = q.end;
      std::string value = std::move(q.value);
      push(TokenKind::kString, b, e, value);
      i = e;
      continue;
    }
    auto two = [&](const char* s) { return text.compare(i, 2, s) == 0; };
    TokenKind k = TokenKind::kEnd;
    std::size_t len = 1;
    if (two(":-"))
      k = TokenKind::kIf, len = 2;
    else if (two("?-"))
      k = TokenKind::kQuery, len = 2;
    else if (two("<="))
      k = TokenKind::kLe, len = 2;
    else if (two(">="))
      k = TokenKind::kGe, len = 2;
    else if (two("!="))
      k = TokenKind::kNe, len = 2;
    else if (two("\\="))
      k = TokenKind::kNe, len = 2;
    else if (c == '(')
      k = TokenKind::kLParen;
    else if (c == ')')
      k = TokenKind::kRParen;
    else if (c == '{')
      k = TokenKind::kLBrace;
    else if (c == '}')
      k = TokenKind::kRBrace;
    else if (c == ',')
      k = TokenKind::kComma;
    else if (c == '.')
      k = TokenKind::kDot;
    else if (c == '+')
      k = TokenKind::kPlus;
    else if (c == '-')
      k = TokenKind::kMinus;
    else if (c == '*')
      k = TokenKind::kStar;
    else if (c == '/')
      k = TokenKind::kSlash;
    else if (c == '@')
      k = TokenKind::kAt;
    else if (c == '=')
      k = TokenKind::kEq;
    else if (c == '<')
      k = TokenKind::kLt;
    else if (c == '>')
      k = TokenKind::kGt;
    if (k == TokenKind::kEnd) {
      std::string shown = std::isprint(uc) ? std::string(1, c) : "\\x" + std::to_string(static_cast<int>(uc));
      sink.error("E001", span(b, b + 1), "unexpected character `" + shown + "`");
      ++i;
      continue;
    }
    push(k, b, b + len);
    i += len;
  }
  Token end;
  end.kind = TokenKind::kEnd;
  end.span = span(n, n);
  out.push_back(end);
  return out;
}

std::string dump_tokens(const std::vector<Token>& tokens) {
  std::string s;
  for (const Token& t : tokens) {
    s += std::to_string(t.span.begin) + "-" + std::to_string(t.span.end) + " " + token_kind_name(t.kind);
    if (!t.text.empty()) s += " " + (t.quoted ? quote_atom(t.text) : t.text);
    s += "\n";
  }
  return s;
}

}  // namespace cramq::datalog
