// Scans of JSON text before (or instead of) a parser: how deeply it nests, integer literals that no
// 64-bit integer holds, and where in a line a value is (for messages: the parser keeps no positions).
// nlohmann's parser is iterative but dump() and the tree walks are recursive, so a text nested 200,000 deep
// (400 KB, well under the metadata limit) would overflow the stack; and the parser silently makes a float of
// -9223372036854775809. Internal to cramq_log; used by the reader (header metadata), the writer and `convert`
// (every line).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace cramq::log::detail {

// Header metadata is free-form but shallow in practice (a few objects); docs/log-format.md states it.
inline constexpr std::size_t kMaxMetadataDepth = 64;
// A JSON Lines line: a term of depth 256 (format.h kMaxTermDepth) is an object and an array per level.
inline constexpr std::size_t kMaxJsonLineDepth = 2 * 256 + 16;

// The deepest nesting of objects and arrays in `text`; it stops counting (and returns limit + 1) as
// soon as the limit is passed. Text that is not valid JSON gets a meaningless but bounded answer.
// Calls `f(text, i)` for each index i of `text` outside JSON strings; `f` returns the index to go
// on from (at least i), or text.size() to stop.
template <typename F>
void for_each_outside_strings(std::string_view text, F f) {
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else {
      i = f(text, i);
    }
  }
}

inline std::size_t json_depth(std::string_view text, std::size_t limit) {
  std::size_t depth = 0;
  std::size_t deepest = 0;
  for_each_outside_strings(text, [&](std::string_view t, std::size_t i) {
    char c = t[i];
    if (c == '{' || c == '[') {
      if (++depth > deepest) deepest = depth;
      if (deepest > limit) return t.size();
    } else if ((c == '}' || c == ']') && depth > 0) {
      --depth;
    }
    return i;
  });
  return deepest > limit ? limit + 1 : deepest;
}

// The 1-based column of the first integer literal (no fraction, no exponent) outside strings that is
// below INT64_MIN or above UINT64_MAX, or 0 when there is none.
inline std::size_t json_integer_out_of_range(std::string_view text) {
  static constexpr std::string_view kMaxNegative = "9223372036854775808";   // -INT64_MIN
  static constexpr std::string_view kMaxPositive = "18446744073709551615";  // UINT64_MAX
  std::size_t column = 0;
  for_each_outside_strings(text, [&](std::string_view t, std::size_t i) {
    const bool minus = t[i] == '-';
    if (!minus && !(t[i] >= '0' && t[i] <= '9')) return i;
    std::size_t digits = minus ? i + 1 : i;
    std::size_t end = digits;
    while (end < t.size() && t[end] >= '0' && t[end] <= '9') ++end;
    bool is_float = end < t.size() && (t[end] == '.' || t[end] == 'e' || t[end] == 'E');
    std::string_view number = t.substr(digits, end - digits);
    std::string_view limit = minus ? kMaxNegative : kMaxPositive;
    if (!is_float && (number.size() > limit.size() || (number.size() == limit.size() && number > limit))) {
      column = i + 1;
      return t.size();
    }
    // Skip the rest of the number (fraction, exponent), whose digits are no integer of their own.
    while (end < t.size() && ((t[end] >= '0' && t[end] <= '9') || t[end] == '.' || t[end] == 'e' ||
                              t[end] == 'E' || t[end] == '+' || t[end] == '-')) {
      ++end;
    }
    return end == i ? i : end - 1;
  });
  return column;
}

// The message for an integer literal that the field it is in cannot hold (times and term integers are
// int64, ids uint64; a literal outside both is refused before parsing), the same wherever it is found.
inline std::string integer_out_of_range(std::string_view literal) {
  return "integer " + std::string(literal) + " is out of range";
}

// One step of a path into a JSON value: an object key or an array index.
struct JsonStep {
  std::string key;
  std::size_t index = 0;
  bool is_index = false;
};

namespace json_scan_internal {

inline std::size_t skip_space(std::string_view t, std::size_t i) {
  while (i < t.size() && (t[i] == ' ' || t[i] == '\t' || t[i] == '\r' || t[i] == '\n')) ++i;
  return i;
}
// `i` at an opening quote: the index after the closing one.
inline std::size_t skip_string(std::string_view t, std::size_t i) {
  for (++i; i < t.size(); ++i) {
    if (t[i] == '\\') {
      ++i;
    } else if (t[i] == '"') {
      return i + 1;
    }
  }
  return t.size();
}
// `i` at the start of a value: the index after it. Iterative, whatever the nesting.
inline std::size_t skip_value(std::string_view t, std::size_t i) {
  if (i >= t.size()) return i;
  if (t[i] == '"') return skip_string(t, i);
  if (t[i] != '{' && t[i] != '[') {
    while (i < t.size() && t[i] != ',' && t[i] != '}' && t[i] != ']' && t[i] != ' ' && t[i] != '\t' &&
           t[i] != '\r' && t[i] != '\n') {
      ++i;
    }
    return i;
  }
  std::size_t depth = 0;
  while (i < t.size()) {
    char c = t[i];
    if (c == '"') {
      i = skip_string(t, i);
      continue;
    }
    if (c == '{' || c == '[') ++depth;
    if ((c == '}' || c == ']') && --depth == 0) return i + 1;
    ++i;
  }
  return i;
}
// The text of the key string at [begin, end), escapes decoded.
inline std::string key_text(std::string_view t, std::size_t begin, std::size_t end) {
  std::string_view raw = t.substr(begin + 1, end - begin - 2);
  if (raw.find('\\') == std::string_view::npos) return std::string(raw);
  auto j = nlohmann::json::parse(t.substr(begin, end - begin), nullptr, /*allow_exceptions=*/false);
  return j.is_string() ? j.get<std::string>() : std::string(raw);
}

}  // namespace json_scan_internal

// The 1-based byte column in `text` (one line of valid JSON) of the value at `path`, or of its last
// key itself when `key_column`; a key that occurs more than once in its object is taken at its
// `occurrence`-th time in the last step, its first elsewhere. 0 when the path is not in the text.
inline std::size_t json_column(std::string_view text, const std::vector<JsonStep>& path,
                               std::size_t occurrence = 1, bool key_column = false) {
  using namespace json_scan_internal;
  std::size_t pos = skip_space(text, 0);
  for (std::size_t s = 0; s < path.size(); ++s) {
    const JsonStep& step = path[s];
    const bool last = s + 1 == path.size();
    const char open = step.is_index ? '[' : '{';
    if (pos >= text.size() || text[pos] != open) return 0;
    ++pos;
    std::size_t seen = 0;
    for (std::size_t k = 0;; ++k) {
      pos = skip_space(text, pos);
      if (pos >= text.size() || text[pos] == ']' || text[pos] == '}') return 0;
      std::size_t key_at = pos;
      bool match;
      if (step.is_index) {
        match = k == step.index;
      } else {
        std::size_t key_end = skip_string(text, pos);
        match = key_text(text, pos, key_end) == step.key && (!last || ++seen == occurrence);
        pos = skip_space(text, key_end);
        if (pos >= text.size() || text[pos] != ':') return 0;
        pos = skip_space(text, pos + 1);
      }
      if (match) {
        if (last) return (key_column && !step.is_index ? key_at : pos) + 1;
        break;
      }
      pos = skip_space(text, skip_value(text, pos));
      if (pos < text.size() && text[pos] == ',') ++pos;
    }
  }
  return pos + 1;
}

}  // namespace cramq::log::detail
