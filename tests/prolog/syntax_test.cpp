#include "cramq/prolog/syntax.h"

#include <limits>

#include <gtest/gtest.h>

namespace cramq::prolog {
namespace {

TEST(PrologSyntax, LowercaseIdentifiersStayUnquoted) {
  EXPECT_EQ(quote_atom("object"), "object");
  EXPECT_EQ(quote_atom("set_table2"), "set_table2");
}

TEST(PrologSyntax, CapitalizedAtomsAreQuotedSoTheyDoNotReadAsVariables) {
  EXPECT_EQ(quote_atom("Cup1"), "'Cup1'");
  EXPECT_EQ(quote_atom("Achieve"), "'Achieve'");
  EXPECT_EQ(quote_atom("_x"), "'_x'");
  EXPECT_EQ(quote_atom(""), "''");
  EXPECT_EQ(quote_atom("[]"), "'[]'");
}

TEST(PrologSyntax, QuotesBackslashesAndControlCharactersAreEscaped) {
  EXPECT_EQ(quote_atom("it's"), "'it\\'s'");
  EXPECT_EQ(quote_atom("a\\b"), "'a\\\\b'");
  EXPECT_EQ(quote_atom("line\nbreak"), "'line\\nbreak'");
  EXPECT_EQ(quote_atom(std::string("nul\x01") + "x"), "'nul\\x01\\x'");
  EXPECT_EQ(quote_string("say \"hi\""), "\"say \\\"hi\\\"\"");
}

TEST(PrologSyntax, FloatsAlwaysHaveAFractionBeforeTheExponent) {
  EXPECT_EQ(format_float(1.0), "1.0");
  EXPECT_EQ(format_float(0.25), "0.25");
  EXPECT_EQ(format_float(-3.5), "-3.5");
  EXPECT_EQ(format_float(1e21), "1.0e+21");
  EXPECT_EQ(format_float(1.5e-7), "1.5e-07");
  EXPECT_EQ(format_float(std::numeric_limits<double>::infinity()), "1.0Inf");
  EXPECT_EQ(format_float(-std::numeric_limits<double>::infinity()), "-1.0Inf");
  EXPECT_EQ(format_float(std::numeric_limits<double>::quiet_NaN()), "1.5NaN");
}

}  // namespace
}  // namespace cramq::prolog
