#include "diff_groups.h"

#include <algorithm>
#include <map>

namespace cramq::report {

std::string task_key(const TaskRow& task) {
  return task.goal.empty() ? task.name : task.name + "[" + task.goal + "]";
}

std::string LogicalTask::segment() const {
  if (recovery) return key + "#r" + std::to_string(occurrence);
  return occurrence > 1 ? key + "#" + std::to_string(occurrence) : key;
}

std::vector<LogicalTask> group_siblings(const EpisodeData& episode,
                                        const std::vector<std::size_t>& siblings) {
  const auto& tasks = episode.tasks;
  // Attempts: consecutive occurrences of a key (other keys may run in between) join one logical task
  // while the earlier ones failed.
  std::map<std::string, std::size_t> open;  // key -> index in `groups` of the logical task still open
  std::vector<LogicalTask> groups;
  for (std::size_t i : siblings) {
    std::string key = task_key(tasks[i]);
    auto it = open.find(key);
    if (it == open.end()) {
      LogicalTask g;
      g.key = key;
      groups.push_back(std::move(g));
      it = open.emplace(std::move(key), groups.size() - 1).first;
    }
    groups[it->second].attempts.push_back(i);
    if (tasks[i].outcome != "Failed") open.erase(it);
  }
  // `groups` is ordered by first attempt already: a group is created at its first attempt.

  // Recovery: everything that started strictly between the first and the last attempt of a retried task.
  for (std::size_t owner = 0; owner < groups.size(); ++owner) {
    const LogicalTask& g = groups[owner];
    if (g.attempts.size() < 2) continue;
    const TimeNs lo = tasks[g.first()].t_start;
    const TimeNs hi = tasks[g.last()].t_start;
    for (std::size_t h = 0; h < groups.size(); ++h) {
      if (h == owner || groups[h].recovery) continue;
      const bool inside =
          std::all_of(groups[h].attempts.begin(), groups[h].attempts.end(),
                      [&](std::size_t a) { return tasks[a].t_start > lo && tasks[a].t_start < hi; });
      if (inside) {
        groups[h].recovery = true;
        groups[h].owner = owner;
      }
    }
  }

  std::map<std::pair<std::string, bool>, int> seen;
  for (LogicalTask& g : groups) g.occurrence = ++seen[{g.key, g.recovery}];
  return groups;
}

}  // namespace cramq::report
