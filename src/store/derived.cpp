#include "derived.h"

#include <algorithm>
#include <string>
#include <string_view>
#include <unordered_map>

namespace cramq::store {

namespace {

// Drops empty intervals and merges touching intervals of the same value, in place; input in time order.
void normalize(std::vector<Interval>& intervals) {
  std::size_t out = 0;
  for (const Interval& interval : intervals) {
    if (interval.end <= interval.begin) continue;
    if (out > 0 && intervals[out - 1].value == interval.value && intervals[out - 1].end == interval.begin) {
      intervals[out - 1].end = interval.end;
      continue;
    }
    intervals[out++] = interval;
  }
  intervals.resize(out);
}

}  // namespace

std::vector<Interval> value_intervals(std::vector<Change> changes) {
  std::stable_sort(changes.begin(), changes.end(),
                   [](const Change& a, const Change& b) { return a.t < b.t; });
  std::vector<Interval> intervals;
  intervals.reserve(changes.size());
  for (std::size_t i = 0; i < changes.size(); ++i) {
    const TimeNs end = i + 1 < changes.size() ? changes[i + 1].t : kOpenEnd;
    intervals.push_back(Interval{changes[i].value, changes[i].t, end});
  }
  normalize(intervals);
  return intervals;
}

EdgeIntervals edge_intervals(std::vector<Edge> edges) {
  std::stable_sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.t < b.t; });
  EdgeIntervals result;
  bool open = false;
  TimeNs begin = 0;
  for (const Edge& edge : edges) {
    if (edge.begin) {
      if (open) {
        ++result.repeated_begins;
      } else {
        open = true;
        begin = edge.t;
      }
    } else if (open) {
      result.intervals.push_back(Interval{0, begin, edge.t});
      open = false;
    } else {
      ++result.ends_without_begin;
    }
  }
  if (open) result.intervals.push_back(Interval{0, begin, kOpenEnd});
  normalize(result.intervals);
  return result;
}

std::vector<ClosureRow> task_closure(const std::vector<std::int64_t>& parents, std::uint64_t* cycles) {
  std::vector<ClosureRow> rows;
  const std::size_t n = parents.size();
  if (cycles != nullptr) *cycles = 0;
  for (std::size_t task = 0; task < n; ++task) {
    std::int64_t ancestor = parents[task];
    std::int64_t depth = 1;
    while (ancestor >= 0 && static_cast<std::size_t>(ancestor) < n) {
      // A chain longer than the number of tasks has a cycle.
      if (depth > static_cast<std::int64_t>(n) || static_cast<std::size_t>(ancestor) == task) {
        if (cycles != nullptr) ++*cycles;
        break;
      }
      rows.push_back(ClosureRow{static_cast<std::size_t>(ancestor), task, depth});
      ancestor = parents[static_cast<std::size_t>(ancestor)];
      ++depth;
    }
  }
  if (cycles != nullptr && *cycles > 0) {
    // Inside a cycle a pair can be reached twice; keep the shortest depth (rows are keyed by pair).
    std::stable_sort(rows.begin(), rows.end(), [](const ClosureRow& a, const ClosureRow& b) {
      return a.ancestor != b.ancestor       ? a.ancestor < b.ancestor
             : a.descendant != b.descendant ? a.descendant < b.descendant
                                            : a.depth < b.depth;
    });
    rows.erase(std::unique(rows.begin(), rows.end(),
                           [](const ClosureRow& a, const ClosureRow& b) {
                             return a.ancestor == b.ancestor && a.descendant == b.descendant;
                           }),
               rows.end());
  }
  return rows;
}

namespace {

// A name as a path segment: `/` separates segments and `#` starts a sibling index, so both (and the
// escape itself) are backslash-escaped inside a name.
void append_segment_name(std::string& out, std::string_view name) {
  for (char c : name) {
    if (c == '/' || c == '#' || c == '\\') out += '\\';
    out += c;
  }
}

}  // namespace

std::vector<std::string> task_paths(const std::vector<std::int64_t>& parents,
                                    const std::vector<std::string>& names,
                                    const std::vector<TimeNs>& starts) {
  const std::size_t n = parents.size();
  // Parents as a forest: an index out of range is no parent, and a cycle (only a broken log has one) is
  // cut where the walk up from a task first meets itself, as task_closure does.
  std::vector<std::int64_t> parent(parents);
  for (std::int64_t& p : parent) {
    if (p < 0 || static_cast<std::size_t>(p) >= n) p = -1;
  }
  std::vector<char> state(n, 0);  // 0 unseen, 1 on the current walk, 2 done
  std::vector<std::size_t> walk;
  for (std::size_t i = 0; i < n; ++i) {
    walk.clear();
    std::size_t at = i;
    while (state[at] == 0) {
      state[at] = 1;
      walk.push_back(at);
      if (parent[at] < 0) break;
      const auto up = static_cast<std::size_t>(parent[at]);
      if (state[up] == 1) {
        parent[at] = -1;  // the edge that closes the cycle
        break;
      }
      at = up;
    }
    for (std::size_t w : walk) state[w] = 2;
  }
  // Children of each task (and of the root, at index n) in start order, then log order.
  std::vector<std::vector<std::size_t>> children(n + 1);
  for (std::size_t i = 0; i < n; ++i)
    children[parent[i] < 0 ? n : static_cast<std::size_t>(parent[i])].push_back(i);
  std::vector<std::string> paths(n);
  std::vector<std::size_t> todo{n};
  while (!todo.empty()) {
    const std::size_t node = todo.back();
    todo.pop_back();
    std::vector<std::size_t>& kids = children[node];
    std::stable_sort(kids.begin(), kids.end(),
                     [&](std::size_t a, std::size_t b) { return starts[a] < starts[b]; });
    std::unordered_map<std::string_view, int> seen;
    for (std::size_t kid : kids) {
      const int k = ++seen[names[kid]];
      std::string& path = paths[kid];
      if (node != n) path = paths[node] + "/";
      append_segment_name(path, names[kid]);
      if (k > 1) path += "#" + std::to_string(k);
      todo.push_back(kid);
    }
  }
  return paths;
}

Chains designator_chains(const std::vector<TimeNs>& created, std::vector<Equate> equates) {
  const std::size_t n = created.size();
  Chains result;
  std::stable_sort(equates.begin(), equates.end(),
                   [](const Equate& a, const Equate& b) { return a.t < b.t; });

  std::vector<std::size_t> chain_of(n);
  std::vector<std::vector<std::size_t>> chains(n);
  // The open newest interval of each designator: (newest, begin).
  std::vector<std::size_t> newest(n);
  std::vector<TimeNs> since(created);
  for (std::size_t d = 0; d < n; ++d) {
    chain_of[d] = d;
    chains[d] = {d};
    newest[d] = d;
    result.pairs.push_back(ChainPair{d, d, created[d]});
  }
  for (const Equate& equate : equates) {
    if (equate.newer >= n || equate.previous >= n || equate.newer == equate.previous) continue;
    std::size_t a = chain_of[equate.newer];
    std::size_t b = chain_of[equate.previous];
    if (a != b) {
      for (std::size_t x : chains[a]) {
        for (std::size_t y : chains[b]) {
          result.pairs.push_back(ChainPair{x, y, equate.t});
          result.pairs.push_back(ChainPair{y, x, equate.t});
        }
      }
      // Merge the smaller chain into the larger.
      if (chains[a].size() < chains[b].size()) std::swap(a, b);
      for (std::size_t y : chains[b]) chain_of[y] = a;
      chains[a].insert(chains[a].end(), chains[b].begin(), chains[b].end());
      chains[b].clear();
    }
    for (std::size_t member : chains[a]) {
      if (newest[member] == equate.newer) continue;
      // An equate stamped before a member's own creation (clocks of two threads) starts at creation.
      const TimeNs t = std::max(equate.t, since[member]);
      if (t > since[member]) result.newest.push_back(NewestRow{member, newest[member], since[member], t});
      newest[member] = equate.newer;
      since[member] = t;
    }
  }
  for (std::size_t d = 0; d < n; ++d) result.newest.push_back(NewestRow{d, newest[d], since[d], kOpenEnd});
  return result;
}

}  // namespace cramq::store
