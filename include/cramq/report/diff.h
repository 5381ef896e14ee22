// Comparing two episodes (`cramq diff`): align the task trees, then list what changed.
//
// Alignment (documented for users in docs/reports.md, "How diff aligns two task trees"):
//  * A task's key is (name, goal). Children of two aligned tasks are aligned key by key; top-level
//    tasks are aligned the same way.
//  * Retries: among siblings with the same key, in start order, an occurrence that Failed and is
//    followed by another occurrence of the same key is an earlier attempt of that occurrence. The
//    attempts up to and including the first one that did not fail form one *logical task*; its outcome
//    is the last attempt's. The k-th logical task of a key in A is aligned with the k-th in B, so extra
//    attempts show up as `retries`, never as added tasks; an extra iteration of a loop (an extra
//    logical task) shows up as added/missing.
//  * Recovery: a sibling (any key) whose attempts all start after a logical task's first attempt and
//    before its last attempt ran between two attempts, as recovery (re-perceive, re-position). Recovery
//    tasks are aligned among themselves; unmatched ones are listed in that logical task's `retries`
//    entry, not as added/missing.
//  * Aligned logical tasks recurse into their last attempts' children. An unmatched logical task is
//    reported once (its subtree is not listed again).
// Each fact is reported once, in one category:
//  added/missing  a logical task in B (A) without a counterpart
//  outcome        the outcome of aligned logical tasks differs (Done -> Failed)
//  failures       the failure classes raised by an aligned logical task (its own, and in the subtrees of
//                 its earlier attempts) differ in count, per class
//  retries        aligned logical tasks took a different number of attempts
//  goals          a goal term achieved (some task with it ended Done) in one episode and not the other
//  duration       aligned logical tasks (first attempt's start to last attempt's end) differ by more than
//                 both thresholds
//  occasions      an occasion holds at the end of one episode and not the other
//  episodes       (batch only) an episode name present in one set and not the other
// Pure functions over loaded data; no I/O except the database reads of diff_databases.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/core/time.h"
#include "cramq/report/episode.h"

namespace cramq::report {

enum class DiffCategory {
  kAdded,
  kMissing,
  kOutcome,
  kFailures,
  kRetries,
  kGoals,
  kDuration,
  kOccasions,
  kEpisodes,
};
inline constexpr std::size_t kDiffCategoryCount = 9;

const char* diff_category_name(DiffCategory category);
// "added,outcome", "all" (every category) or "none" (an empty list). Unknown names are InvalidArgument.
Result<std::vector<DiffCategory>> parse_diff_categories(std::string_view list);

struct DiffOptions {
  // A duration change is reported when |B - A| exceeds both of these.
  double duration_ratio = 0.5;                 // relative to A's duration
  TimeNs duration_min = 500 * kNanosPerMilli;  // absolute
};

struct Difference {
  DiffCategory category = DiffCategory::kAdded;
  // The logical task's path from the root: `/Name[Goal]/Name[Goal]#2` (#k: the k-th logical task with
  // that key among its siblings; [Goal] omitted for tasks without a goal). For goals and occasions the
  // term itself; for episodes the episode name.
  std::string subject;
  std::string
      a;  // the value in A ("" when absent), e.g. "Done", "2 attempts", "3.100s", "1 x ManipulationFailed"
  std::string b;       // the value in B
  std::string detail;  // extra words for people, e.g. the recovery tasks of a retry; may be empty
};

struct EpisodeDiff {
  EpisodeSummary a;
  EpisodeSummary b;
  std::vector<Difference> differences;  // grouped by category, in the order of DiffCategory

  std::size_t count(DiffCategory category) const;
};

EpisodeDiff diff_episodes(const EpisodeData& a, const EpisodeData& b, const DiffOptions& options = {});

// Batch comparison of two databases: episodes are paired by name (the k-th episode of a name in A, by
// wall-clock start, with the k-th in B); when each database holds exactly one episode they are paired
// whatever their names.
struct BatchDiff {
  std::vector<EpisodeDiff> pairs;
  std::vector<EpisodeSummary> only_in_a;
  std::vector<EpisodeSummary> only_in_b;

  std::size_t count(DiffCategory category) const;
};

Result<BatchDiff> diff_databases(store::Database& a, store::Database& b, const DiffOptions& options = {});

// True when some category in `fail_on` has a difference.
bool has_differences(const BatchDiff& diff, const std::vector<DiffCategory>& fail_on);

// Text for people: one line per difference, a summary line per pair.
std::string format_diff_text(const BatchDiff& diff);
// JSON for machines: {"pairs": [{"a": {...}, "b": {...}, "counts": {...}, "differences": [...]}],
// "only_in_a": [...], "only_in_b": [...], "counts": {...}} (schema in docs/reports.md).
std::string format_diff_json(const BatchDiff& diff);

}  // namespace cramq::report
