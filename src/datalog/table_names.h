// The SQL names of the tables a compiled program uses for its predicates. One place, so that the
// lowering (which writes SQL reading `temp.cramq_csv_…`) and the engine (which creates and fills
// those tables) cannot disagree: they did once, and `--facts My_Colors=f.csv` failed with "no such
// table" because one side dropped the `_` and the other kept it.
#pragma once

#include <string>

namespace cramq::datalog {

// A predicate key (`Name/arity`, `Name+/2`, `$query/3`) as an SQL identifier part: letters and digits
// kept, every other character spelled out (`_` -> `__`, `/` -> `_`, `+` -> `_plus`, `$` -> `q_`),
// so distinct keys give distinct names (`My_Colors/1` and `MyColors/1` do not collide). The result
// contains only [A-Za-z0-9_], whatever the key holds: it is safe to paste into SQL.
std::string key_identifier(const std::string& key);

// The temp table (without the `temp.` schema) holding the rows of a `--facts` relation.
std::string csv_table_name(const std::string& key);

}  // namespace cramq::datalog
