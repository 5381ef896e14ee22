// The derived tables of an episode (docs/schema.md, "Derived tables and open ends"), computed in memory
// from the episode's events before they are written. Pure functions, no SQLite: tested on their own.
//
// Ordering rule: a log interleaves several producer threads, so file order is not time order. Every
// function here first orders the changes of one key (one fluent, one occasion, one designator) by time,
// stably, so that changes at the same instant keep their file order and the last one wins.
// Intervals are half-open [begin, end); an empty interval is never produced, adjacent intervals of the
// same value are merged, and what is still open at the end of the log ends at kOpenEnd.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cramq/core/time.h"

namespace cramq::store {

struct Interval {
  std::int64_t value = 0;
  TimeNs begin = 0;
  TimeNs end = 0;
};

// A state that has one value at a time (a fluent, a designator's resolved value, a task's status):
// each change holds until the next change of the same state.
struct Change {
  TimeNs t = 0;
  std::int64_t value = 0;
};
std::vector<Interval> value_intervals(std::vector<Change> changes);

// An occasion (or a designator property) begins and ends. A begin while it holds and an end while it
// does not hold change nothing and are counted.
struct Edge {
  TimeNs t = 0;
  bool begin = true;
};
struct EdgeIntervals {
  std::vector<Interval> intervals;  // value is unused (0)
  std::uint64_t ends_without_begin = 0;
  std::uint64_t repeated_begins = 0;
};
EdgeIntervals edge_intervals(std::vector<Edge> edges);

// Task closure: parents[i] is the index of task i's parent, or -1. One row per (ancestor, descendant)
// with depth >= 1. A parent cycle (only a broken log has one) is cut where it closes; `cycles` counts it.
struct ClosureRow {
  std::size_t ancestor = 0;
  std::size_t descendant = 0;
  std::int64_t depth = 0;
};
std::vector<ClosureRow> task_closure(const std::vector<std::int64_t>& parents, std::uint64_t* cycles);

// Task paths (docs/schema.md, tasks.path): each task's names from its top-level task, joined by `/`, a
// name that a sibling before it (by start time, then index) already had followed by `#k` (k >= 2):
// `set-table/transport#2/fetch/grasp`. `/`, `#` and `\` inside a name are escaped with `\`. A parent
// cycle is cut where the walk up from a task first meets itself (as task_closure cuts it); an index
// out of range is no parent. Unique among the tasks given.
std::vector<std::string> task_paths(const std::vector<std::int64_t>& parents,
                                    const std::vector<std::string>& names, const std::vector<TimeNs>& starts);

// Designator equate chains. designators[i] is created at created[i]; an equate makes `newer` the newest
// description of the whole (merged) chain from time t on (design.md: a query about d sees the newest
// description in its chain as of t). Equates naming an index out of range are skipped by the caller.
struct Equate {
  std::size_t newer = 0;
  std::size_t previous = 0;
  TimeNs t = 0;
};
struct ChainPair {
  std::size_t designator = 0;
  std::size_t member = 0;
  TimeNs t_from = 0;
};
struct NewestRow {
  std::size_t designator = 0;
  std::size_t newest = 0;
  TimeNs begin = 0;
  TimeNs end = 0;
};
struct Chains {
  std::vector<ChainPair> pairs;   // reflexive and symmetric
  std::vector<NewestRow> newest;  // every designator has rows from its creation on
};
Chains designator_chains(const std::vector<TimeNs>& created, std::vector<Equate> equates);

}  // namespace cramq::store
