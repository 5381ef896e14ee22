#include "cramq/prolog/syntax.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "cramq/core/quote.h"

namespace cramq::prolog {

namespace {

bool is_plain_atom(std::string_view name) {
  if (name.empty() || !(name[0] >= 'a' && name[0] <= 'z')) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

std::string quote_atom(std::string_view name) {
  if (is_plain_atom(name)) return std::string(name);
  std::string out = "'";
  append_escaped(out, name, '\'', ControlChars::kHexEscape);  // SWI-Prolog reads UTF-8 source
  out += '\'';
  return out;
}

std::string quote_string(std::string_view value) {
  std::string out = "\"";
  append_escaped(out, value, '"', ControlChars::kHexEscape);
  out += '"';
  return out;
}

std::string format_float(double value) {
  if (std::isnan(value)) return "1.5NaN";
  if (std::isinf(value)) return value > 0 ? "1.0Inf" : "-1.0Inf";
  char buffer[64];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (ec != std::errc()) return "1.5NaN";
  std::string text(buffer, end);
  const auto e = text.find_first_of("eE");
  const auto dot = text.find('.');
  if (dot == std::string::npos) {
    // ISO Prolog needs digits on both sides of the point; "1e+21" would not read as a float.
    if (e == std::string::npos) {
      text += ".0";
    } else {
      text.insert(e, ".0");
    }
  }
  return text;
}

}  // namespace cramq::prolog
