// caret_excerpt: the source line and the caret under a diagnostic's span.
#include "cramq/core/caret_excerpt.h"

#include <gtest/gtest.h>

#include <string>

namespace cramq {
namespace {

TEST(CaretExcerpt, AShortLineIsShownWholeWithTheSpanUnderlined) {
  EXPECT_EQ(caret_excerpt("Foo(x) :- Bar(y).", 11, 3), "  Foo(x) :- Bar(y).\n            ^~~\n");
  EXPECT_EQ(caret_excerpt("abc", 1), "  abc\n  ^\n");
}

TEST(CaretExcerpt, TabsStayTabsAndUtf8CharactersCountOnce) {
  EXPECT_EQ(caret_excerpt("\tx = y", 4, 1), "  \tx = y\n  \t  ^\n");
  // "Bär" is 4 bytes, 3 characters: the caret under `(` is 3 columns in.
  EXPECT_EQ(caret_excerpt("Bär(x)", 5, 1), "  Bär(x)\n     ^\n");
}

TEST(CaretExcerpt, ACaretAfterTheLastCharacterIsDrawn) {
  EXPECT_EQ(caret_excerpt("Foo(x", 6, 1), "  Foo(x\n       ^\n");
}

TEST(CaretExcerpt, AWideLineIsCutAroundTheCaret) {
  std::string line(5000, 'a');
  line.replace(3000, 3, "BAD");
  const std::string out = caret_excerpt(line, 3001, 3);
  const std::size_t newline = out.find('\n');
  const std::string shown = out.substr(0, newline);
  const std::string caret = out.substr(newline + 1);
  EXPECT_EQ(shown.substr(0, 5), "  …");            // cut before
  EXPECT_EQ(shown.substr(shown.size() - 3), "…");  // and after
  // Two spaces, the ellipsis, kExcerptWidth characters, the ellipsis.
  EXPECT_EQ(shown.size(), 2 + 3 + kExcerptWidth + 3);
  const std::size_t bad = shown.find("BAD");
  ASSERT_NE(bad, std::string::npos);
  // The caret sits under B: the ellipsis is 3 bytes but one column.
  EXPECT_EQ(caret, std::string(bad - 2, ' ') + "^~~\n");
}

TEST(CaretExcerpt, ACutNeverSplitsACharacter) {
  std::string line;
  for (int i = 0; i < 300; ++i) line += "é";  // 2 bytes each
  const std::string out = caret_excerpt(line, 2 * 200 + 1, 1);
  const std::string shown = out.substr(0, out.find('\n'));
  // Only whole characters between the ellipses.
  const std::string inner = shown.substr(2 + 3, shown.size() - 2 - 6);
  EXPECT_EQ(inner.size(), 2 * kExcerptWidth);
  EXPECT_EQ(inner, std::string(line.substr(0, 2 * kExcerptWidth)));
}

TEST(CaretExcerpt, TildesStopAtTheEndOfWhatIsShown) {
  std::string line(1000, 'x');
  const std::string out = caret_excerpt(line, 10, 900);
  const std::string caret = out.substr(out.find('\n') + 1);
  EXPECT_EQ(caret, "  " + std::string(9, ' ') + "^" + std::string(kExcerptWidth - 9 - 1, '~') + "\n");
}

}  // namespace
}  // namespace cramq
