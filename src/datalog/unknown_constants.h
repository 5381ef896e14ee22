// A warning for each constant of the user's rules and query that no episode of the database holds
// (docs/query-language.md, "Constants the database does not hold"): a query that names a routine
// `Navigate` where the recorder wrote `navigate` answers nothing, and without this says nothing.
#pragma once

#include <vector>

#include "sql_session.h"

#include "compiler.h"

namespace cramq::datalog {

// W002 for each atom, compound functor (with its arity) or string in a body literal of a unit that is
// not the library, that the database's `terms` table does not hold, with a did-you-mean from the
// database's own atoms (compared without case, `-`, `_` and quotes: `Navigate` -> `'navigate'`).
// A constant that a fact of the program holds is not reported; nor is anything when the database
// holds no term at all. `db` is read only; the caller holds any transaction.
std::vector<Diagnostic> unknown_constant_warnings(const Compilation& compilation, SqlSession& session);

}  // namespace cramq::datalog
