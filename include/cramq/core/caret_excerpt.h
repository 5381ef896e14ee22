// The two lines under a `file:line:column: message` diagnostic: the source line and a caret (`^~~~`)
// under the span. Every diagnostic with a caret (Datalog programs, --map files) is drawn here.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace cramq {

// The widest source text shown: a longer line (a minified JSON file, a generated program on one line)
// is cut to this many characters around the caret, with `…` where text was cut.
inline constexpr std::size_t kExcerptWidth = 100;

// "  LINE\n  PAD^~~\n": `line` without its newline, `column` the 1-based byte column of the span's
// first byte, `length` its length in bytes (at least 1 caret is drawn; the tildes stop at the end of
// what is shown). The pad keeps tabs as tabs and counts one column per UTF-8 character, so that the
// caret lines up in a terminal; cuts never split a character.
std::string caret_excerpt(std::string_view line, std::size_t column, std::size_t length = 1);

}  // namespace cramq
