// `cramq export --prolog`: a cramq database as Prolog facts that SWI-Prolog consults, for KnowRob/CRAM
// users and for the benchmark race (docs/prolog-export.md lists every predicate).
//
// One fact predicate per built-in relation of design.md, in snake_case, each with the episode (the
// integer episodes.episode) as its first argument, e.g.
//   task(1, 17).  task_goal(1, 17, 'Achieve'('ObjectInHand'('Cup1'))).  task_end(1, 17, 2500000000).
// Terms are Prolog terms with the paper's functor names (quoted: `'Achieve'`); designators are
// `desig(Id)` with Id the database-wide designator id; pose terms are `'Pose'(X, Y, Z, Qw, Qx, Qy, Qz)`;
// times are integer nanoseconds since the episode start, and an interval that never ended ends at
// 9223372036854775807. The facts of one predicate are contiguous and in a deterministic order (by
// episode, then entity id / time), so that two exports of the same database are byte-identical.
// Predicates without facts are declared `dynamic`, so that calling them fails instead of raising an
// existence error.
#pragma once

#include <cstdint>
#include <map>
#include <ostream>
#include <string>

#include "cramq/core/status.h"
#include "cramq/store/database.h"

namespace cramq::prolog {

struct ExportOptions {
  // pose/10 holds one fact per pose sample (100 Hz per frame): by far the largest predicate. Off, the
  // export skips it (pose/10 is then declared dynamic and empty).
  bool include_poses = true;
};

struct ExportStats {
  std::int64_t facts = 0;
  std::map<std::string, std::int64_t> facts_per_predicate;  // key "name/arity"
  std::int64_t bytes = 0;
};

// Writes the facts of `db` (opened by store::Database, which checked its schema version) to `out`.
// Reads only, in one read transaction. Corruption on rows that break the schema's invariants (a term
// argument that names no term), IOError when `out` fails.
Result<ExportStats> export_facts(store::Database& db, std::ostream& out, const ExportOptions& options = {});

}  // namespace cramq::prolog
