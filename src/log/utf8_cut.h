// Cutting text at a byte limit without splitting a UTF-8 character (#14 item 9): the writer keeps
// names, strings and annotations within 64 KiB, and a cut in the middle of a multi-byte character left
// invalid UTF-8 that later failed JSON output. Internal to cramq_log.
#pragma once

#include <cstddef>
#include <string_view>

namespace cramq::log::detail {

// The longest prefix of `text` of at most `limit` bytes that does not end inside a UTF-8 sequence: a
// cut before a continuation byte (10xxxxxx) moves back to the start of its character (at most 3
// bytes). Text that is not UTF-8 is cut at most 3 bytes early.
inline std::string_view utf8_prefix(std::string_view text, std::size_t limit) {
  if (text.size() <= limit) return text;
  std::size_t cut = limit;
  for (int back = 0; back < 3 && cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80; ++back) {
    --cut;
  }
  return text.substr(0, cut);
}

}  // namespace cramq::log::detail
