// Scans of JSON text before (or instead of) a parser: how deeply it nests, and integer literals that
// no 64-bit integer holds. nlohmann's parser is iterative but dump() and the tree walks are recursive,
// so a text nested 200,000 deep (400 KB, well under the metadata limit) would overflow the stack; and
// the parser silently makes a float of -9223372036854775809. Internal to cramq_log; used by the reader
// (header metadata), the writer and `convert` (every line).
#pragma once

#include <cstddef>
#include <string_view>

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

}  // namespace cramq::log::detail
