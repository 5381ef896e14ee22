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
inline std::size_t json_depth(std::string_view text, std::size_t limit) {
  std::size_t depth = 0;
  std::size_t deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      if (++depth > deepest) deepest = depth;
      if (deepest > limit) return limit + 1;
    } else if ((c == '}' || c == ']') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

// The 1-based column of the first integer literal (no fraction, no exponent) outside strings that is
// below INT64_MIN or above UINT64_MAX, or 0 when there is none.
inline std::size_t json_integer_out_of_range(std::string_view text) {
  static constexpr std::string_view kMaxNegative = "9223372036854775808";   // -INT64_MIN
  static constexpr std::string_view kMaxPositive = "18446744073709551615";  // UINT64_MAX
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
      continue;
    }
    const bool minus = c == '-';
    if (!minus && !(c >= '0' && c <= '9')) continue;
    std::size_t start = i;
    std::size_t digits = minus ? i + 1 : i;
    std::size_t end = digits;
    while (end < text.size() && text[end] >= '0' && text[end] <= '9') ++end;
    bool is_float = end < text.size() && (text[end] == '.' || text[end] == 'e' || text[end] == 'E');
    std::string_view number = text.substr(digits, end - digits);
    std::string_view limit = minus ? kMaxNegative : kMaxPositive;
    if (!is_float && (number.size() > limit.size() || (number.size() == limit.size() && number > limit))) {
      return start + 1;
    }
    i = end == start ? start : end - 1;
  }
  return 0;
}

}  // namespace cramq::log::detail
