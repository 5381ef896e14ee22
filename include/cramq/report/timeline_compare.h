// `cramq timeline --compare A B`: two episodes as one page (docs/reports.md). Each row is a logical
// task aligned as `cramq diff` aligns them (the same keys, retries and recovery: diff.h), with A's
// attempts drawn in the upper half of the row and B's in the lower, on one time axis (both episodes
// from their start); a row named in one of `diff`'s differences carries its categories, and rows
// with a difference below them start open. The page folds, zooms and pans like the timeline page.
// Pure function: no I/O.
#pragma once

#include <string>

#include "cramq/report/diff.h"
#include "cramq/report/episode.h"

namespace cramq::report {

// `diff` is diff_episodes(a, b).
std::string render_compare_html(const EpisodeData& a, const EpisodeData& b, const EpisodeDiff& diff);

}  // namespace cramq::report
