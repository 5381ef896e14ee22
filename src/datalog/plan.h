// Pass 5, plan: chooses each rule body's literal order by estimated cost (docs/query-language.md, "How
// a rule body is planned"). Lowering pins the chosen order in the SQL's join (CROSS JOIN), so the
// order in which a body is written does not decide the plan.
#pragma once

#include <chrono>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "diagnostics.h"
#include "program.h"
#include "statistics_catalog.h"

namespace cramq::datalog {

// The literal orders' search: dynamic programming over the subsets of a body up to this many literals
// (2^n states), greedy beyond.
inline constexpr std::size_t kExhaustivePlanLiterals = 10;

// Replaces ResolvedProgram::schedule (check's first-ready order) with the cheapest order under the cost
// model, and records each scheduled literal's estimated rows in ResolvedProgram::estimated_rows.
// `statistics` may be null (no database: the defaults of the cost model). Returns false when the
// deadline passed (the schedule then stays check's for the rules not planned yet).
// The cheapest order of `clause`'s body when the variables `bound` are known before it starts (a rule
// lowered inline for a negated call, its head variables bound to the caller's values); the clause's
// schedule when no better order is found.
std::vector<std::size_t> plan_body(const ResolvedProgram& program, const StatisticsCatalog* statistics,
                                   const Clause& clause, const std::set<std::string>& bound);

bool plan(ResolvedProgram& program, const StatisticsCatalog* statistics,
          const std::optional<std::chrono::steady_clock::time_point>& deadline);

}  // namespace cramq::datalog
