// caret_excerpt: the source line, cut to a window around the caret when it is wide, and the caret.
#include "cramq/core/caret_excerpt.h"

#include <algorithm>

namespace cramq {
namespace {

bool continuation(char c) {
  return (static_cast<unsigned char>(c) & 0xC0) == 0x80;
}

// The characters of line[from, to), or the count of them.
std::size_t characters(std::string_view line, std::size_t from, std::size_t to) {
  std::size_t n = 0;
  for (std::size_t i = from; i < to; ++i) n += continuation(line[i]) ? 0 : 1;
  return n;
}

// The byte `characters` characters after `from` (or the end).
std::size_t advance(std::string_view line, std::size_t from, std::size_t count) {
  std::size_t i = from;
  while (i < line.size() && count > 0) {
    ++i;
    while (i < line.size() && continuation(line[i])) ++i;
    --count;
  }
  return i;
}

}  // namespace

std::string caret_excerpt(std::string_view line, std::size_t column, std::size_t length) {
  const std::size_t caret = std::min(column > 0 ? column - 1 : 0, line.size());
  std::size_t begin = 0;
  std::size_t end = line.size();
  if (characters(line, 0, line.size()) > kExcerptWidth) {
    // The caret a third of the way in: what led to the error is usually the closer context.
    const std::size_t before = characters(line, 0, caret);
    const std::size_t lead = std::min(before, kExcerptWidth / 3);
    begin = advance(line, 0, before - lead);
    end = advance(line, begin, kExcerptWidth);
  }
  std::string out = "  ";
  std::string pad;
  if (begin > 0) {
    out += "…";
    pad += ' ';
  }
  out.append(line.substr(begin, end - begin));
  if (end < line.size()) out += "…";
  for (std::size_t i = begin; i < caret; ++i) {
    if (continuation(line[i])) continue;
    pad += line[i] == '\t' ? '\t' : ' ';
  }
  const std::size_t shown = characters(line, caret, std::min(end, caret + std::max<std::size_t>(length, 1)));
  out += "\n  " + pad + "^" + std::string(shown > 1 ? shown - 1 : 0, '~') + "\n";
  return out;
}

}  // namespace cramq
