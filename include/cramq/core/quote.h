// How the query language writes text values back: strings double-quoted, atoms bare or single-quoted,
// so that every printed value pastes back into a query (docs/query-language.md, "Lexical rules").
#pragma once

#include <string>
#include <string_view>

namespace cramq {

// How control characters other than \n and \t are written inside quotes: as they are (the query
// language reads them back so), or as ISO Prolog's `\xHH\` (a Prolog reader rejects them raw).
enum class ControlChars { kAsIs, kHexEscape };

// Appends `text` with `quote` and `\` backslash-escaped and newline/tab as \n \t: the one escaping
// shared by the query language's strings and quoted atoms and by the Prolog export.
void append_escaped(std::string& out, std::string_view text, char quote, ControlChars control);

// True when an atom name reads back bare in the query language: `[A-Z][A-Za-z0-9_]*`.
bool is_bare_atom(std::string_view name);
// An atom or functor name as the query language reads it: bare when is_bare_atom, else single-quoted
// with \' \\ \n \t escapes (`'move-base'`, `'Cup #1'`).
std::string quote_atom(std::string_view name);

}  // namespace cramq
