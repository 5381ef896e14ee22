// Text from logs (names, terms, metadata) on its way to a person or another program. Older logs cut
// names mid-character and names may hold terminal escape sequences (#14 items 9 and 13); every
// output path of the CLI passes text through one of these.
#pragma once

#include <string>
#include <string_view>

namespace cramq {

// `text` with every invalid UTF-8 sequence (a cut character, a stray continuation byte, an overlong
// or surrogate encoding) replaced by U+FFFD, as `dump` writes it: for machine-readable output (CSV,
// JSON, Prolog) that must be valid UTF-8 but keeps every valid character as it is.
std::string valid_utf8(std::string_view text);

enum class Newlines { kEscape, kKeep };

// valid_utf8(text) made safe for a terminal: C0 control characters, DEL and the C1 controls
// (U+0080..U+009F) are written as visible escapes (`\e` for ESC, `\t`, `\n`, `\r`, else `\xHH` or
// `\u{HH}`), so that ESC]0;... or ESC[2J in an episode name is shown, not obeyed. With
// Newlines::kKeep, '\n' and '\t' pass through (a whole report), otherwise they are escaped too (one
// table cell or one line).
std::string display_text(std::string_view text, Newlines newlines = Newlines::kEscape);

}  // namespace cramq
