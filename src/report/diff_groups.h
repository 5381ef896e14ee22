// Grouping siblings into logical tasks (attempts and recovery), the first step of aligning two task
// trees. The rule is the one documented in include/cramq/report/diff.h.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "cramq/report/episode.h"

namespace cramq::report {

inline constexpr std::size_t kNoOwner = static_cast<std::size_t>(-1);

struct LogicalTask {
  std::string key;                    // "Name[Goal]" or "Name": the task's key and path segment
  std::vector<std::size_t> attempts;  // task indices, in start order; the last one decides the outcome
  bool recovery = false;              // ran between two attempts of `owner`
  std::size_t owner = kNoOwner;       // index of that logical task in the same sibling list
  int occurrence = 0;                 // 1-based, among logical tasks with the same key and recovery flag

  std::size_t last() const { return attempts.back(); }
  std::size_t first() const { return attempts.front(); }
  // The path segment: key, then "#k" (k > 1) or "#rk" for recovery tasks.
  std::string segment() const;
};

std::string task_key(const TaskRow& task);

// `siblings` are task indices in start order. The result is ordered by each logical task's first attempt.
std::vector<LogicalTask> group_siblings(const EpisodeData& episode, const std::vector<std::size_t>& siblings);

}  // namespace cramq::report
