// Prolog text for cramq values: how atoms, strings, numbers and times are written so that SWI-Prolog
// (and any ISO Prolog) reads them back as the same value. Pure functions, thread-safe.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace cramq::prolog {

// An atom as Prolog text: unquoted when it is a plain lowercase identifier (`foo_bar1`), otherwise
// single-quoted with `\'` and `\\` escapes (`'Cup1'`, `'Achieve'`, `'it''s'` is written `'it\'s'`).
// Capitalized names — the paper's functors and constants — are therefore always quoted, since unquoted
// they would read as variables.
std::string quote_atom(std::string_view name);

// A string as a double-quoted Prolog string ("..."), escaping `"`, `\`, newline, tab and other control
// characters (as `\xHH\`).
std::string quote_string(std::string_view value);

// A float that reads back as the same double: shortest round-trip digits, always with a fraction before
// any exponent (`1.0e21`, not `1e+21`), infinities and NaN as SWI-Prolog's `1.0Inf`, `-1.0Inf`, `1.5NaN`.
std::string format_float(double value);

}  // namespace cramq::prolog
