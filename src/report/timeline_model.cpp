// What the timeline page derives from an episode before drawing it: each failure's route up the task
// tree and its fate, which branches start open, and the place names along the robot's path.
#include <algorithm>
#include <map>
#include <regex>
#include <unordered_map>
#include <unordered_set>

#include "cramq/report/timeline.h"
#include "diff_groups.h"
#include "timeline_geometry.h"

namespace cramq::report {
namespace {

std::vector<std::size_t> parent_indices(const EpisodeData& e) {
  std::vector<std::size_t> parent(e.tasks.size(), kNoTask);
  for (std::size_t i = 0; i < e.tasks.size(); ++i) {
    for (std::size_t c : e.tasks[i].children) parent[c] = i;
  }
  return parent;
}

// The later attempt of `task`'s logical task (diff's retry rule) that ended Done, or kNoTask.
std::size_t successful_retry(const EpisodeData& e, const std::vector<std::size_t>& parent, std::size_t task) {
  const std::vector<std::size_t>& siblings =
      parent[task] == kNoTask ? e.roots : e.tasks[parent[task]].children;
  for (const LogicalTask& g : group_siblings(e, siblings)) {
    const auto at = std::find(g.attempts.begin(), g.attempts.end(), task);
    if (at == g.attempts.end()) continue;
    if (at + 1 != g.attempts.end() && e.tasks[g.last()].outcome == "Done") return g.last();
    return kNoTask;
  }
  return kNoTask;
}

}  // namespace

const char* fate_name(FailureFate fate) {
  switch (fate) {
    case FailureFate::kRecovered:
      return "recovered";
    case FailureFate::kFatal:
      return "fatal";
    case FailureFate::kUnresolved:
      return "unresolved";
  }
  return "unresolved";
}

std::vector<FailureRoute> failure_routes(const EpisodeData& e) {
  const std::vector<std::size_t> parent = parent_indices(e);
  std::unordered_map<std::int64_t, std::size_t> index;
  for (std::size_t i = 0; i < e.tasks.size(); ++i) index.emplace(e.tasks[i].id, i);
  std::vector<FailureRoute> routes;
  routes.reserve(e.failures.size());
  for (std::size_t f = 0; f < e.failures.size(); ++f) {
    FailureRoute r;
    r.failure = f;
    const auto found = index.find(e.failures[f].task);
    if (found == index.end()) {
      routes.push_back(std::move(r));
      continue;
    }
    std::size_t cur = found->second;
    while (true) {
      r.route.push_back(cur);
      const TaskRow& t = e.tasks[cur];
      if (t.outcome.empty() || t.t_end == kOpenEnd) {
        r.fate = FailureFate::kUnresolved;
        break;
      }
      if (t.outcome != "Failed") {  // raised and handled inside the same task
        r.fate = FailureFate::kRecovered;
        r.handler = cur;
        break;
      }
      r.retry = successful_retry(e, parent, cur);
      if (r.retry != kNoTask) {
        r.fate = FailureFate::kRecovered;
        r.handler = parent[cur];
        break;
      }
      if (parent[cur] == kNoTask) {
        r.fate = FailureFate::kFatal;
        break;
      }
      const TaskRow& up = e.tasks[parent[cur]];
      if (up.outcome == "Failed" || up.outcome.empty() || up.t_end == kOpenEnd) {
        cur = parent[cur];
        continue;
      }
      r.fate = FailureFate::kRecovered;  // the parent caught it and went on without a retry
      r.handler = parent[cur];
      break;
    }
    routes.push_back(std::move(r));
  }
  return routes;
}

std::vector<bool> initially_open(const EpisodeData& e, const std::vector<std::int64_t>& highlight) {
  const std::unordered_set<std::int64_t> marked(highlight.begin(), highlight.end());
  std::vector<bool> interesting(e.tasks.size(), false);  // the task itself
  for (std::size_t i = 0; i < e.tasks.size(); ++i) {
    const TaskRow& t = e.tasks[i];
    interesting[i] = t.outcome == "Failed" || t.outcome.empty() || t.t_end == kOpenEnd ||
                     !t.failures.empty() || marked.count(t.id) > 0;
  }
  // Tasks are in start order, so a child comes after its parent: one backward pass sums subtrees.
  const std::vector<std::size_t> parent = parent_indices(e);
  std::vector<bool> below(e.tasks.size(), false);  // something interesting strictly below
  for (std::size_t i = e.tasks.size(); i-- > 0;) {
    if (parent[i] != kNoTask && (interesting[i] || below[i])) below[parent[i]] = true;
  }
  return below;
}

std::vector<PathPlace> path_places(const EpisodeData& e) {
  if (e.robot_path.empty()) return {};
  static const std::regex kLoc(R"(^Loc\(Robot, ([A-Za-z_][A-Za-z0-9_]*)\)$)");
  static const std::regex kAt(R"(^AtLocation\(([A-Za-z_][A-Za-z0-9_]*)\)$)");
  std::map<std::string, PathPlace> places;
  auto add = [&](const std::string& name, TimeNs t) {
    const PathPoint* p = position_at(e.robot_path, t);
    if (p == nullptr) return;
    PathPlace& place = places[name];
    place.name = name;
    place.x += p->x;
    place.y += p->y;
    place.visits += 1;
  };
  std::smatch m;
  for (const OccasionInterval& o : e.occasions) {
    if (!std::regex_match(o.term, m, kLoc)) continue;
    const TimeNs end = o.t_end == kOpenEnd ? e.info.duration : std::min(o.t_end, e.info.duration);
    add(m[1].str(), o.t_begin + (std::max(end, o.t_begin) - o.t_begin) / 2);
  }
  for (const TaskRow& t : e.tasks) {
    if (t.outcome == "Done" && t.t_end != kOpenEnd && std::regex_match(t.goal, m, kAt))
      add(m[1].str(), t.t_end);
  }
  std::vector<PathPlace> out;
  for (auto& entry : places) {
    PathPlace p = entry.second;
    p.x /= p.visits;
    p.y /= p.visits;
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace cramq::report
