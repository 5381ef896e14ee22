#include "cramq/prolog/syntax.h"

#include <charconv>
#include <cmath>
#include <cstdio>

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

void append_escaped(std::string& out, std::string_view text, char quote) {
  for (char c : text) {
    if (c == quote || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      // Control characters would otherwise end the quoted text or be rejected by the reader.
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\x%02x\\", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buffer;
    } else {
      out += c;  // UTF-8 bytes pass through: SWI-Prolog reads source files as UTF-8 (we say so in the header)
    }
  }
}

}  // namespace

std::string quote_atom(std::string_view name) {
  if (is_plain_atom(name)) return std::string(name);
  std::string out = "'";
  append_escaped(out, name, '\'');
  out += '\'';
  return out;
}

std::string quote_string(std::string_view value) {
  std::string out = "\"";
  append_escaped(out, value, '"');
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
