// diff_databases: pairs the episodes of two databases by name and diffs each pair.
#include <algorithm>
#include <map>

#include "cramq/report/diff.h"

namespace cramq::report {

std::size_t BatchDiff::count(DiffCategory category) const {
  if (category == DiffCategory::kEpisodes) return only_in_a.size() + only_in_b.size();
  std::size_t n = 0;
  for (const EpisodeDiff& p : pairs) n += p.count(category);
  return n;
}

bool has_differences(const BatchDiff& diff, const std::vector<DiffCategory>& fail_on) {
  return std::any_of(fail_on.begin(), fail_on.end(), [&](DiffCategory c) { return diff.count(c) > 0; });
}

Result<BatchDiff> diff_databases(store::Database& a, store::Database& b, const DiffOptions& options) {
  auto list_a = list_episodes(a);
  if (!list_a) return list_a.status().with_context("A");
  auto list_b = list_episodes(b);
  if (!list_b) return list_b.status().with_context("B");

  std::vector<std::pair<EpisodeSummary, EpisodeSummary>> pairs;
  BatchDiff out;
  if (list_a->size() == 1 && list_b->size() == 1) {
    pairs.emplace_back(list_a->front(), list_b->front());
  } else {
    auto by_start = [](const EpisodeSummary& x, const EpisodeSummary& y) {
      return std::tie(x.wall_start_ns, x.id) < std::tie(y.wall_start_ns, y.id);
    };
    std::map<std::string, std::vector<EpisodeSummary>> named_a, named_b;
    for (const EpisodeSummary& e : *list_a) named_a[e.name].push_back(e);
    for (const EpisodeSummary& e : *list_b) named_b[e.name].push_back(e);
    for (auto& [name, list] : named_a) std::sort(list.begin(), list.end(), by_start);
    for (auto& [name, list] : named_b) std::sort(list.begin(), list.end(), by_start);
    for (const auto& [name, list] : named_a) {
      const auto it = named_b.find(name);
      const std::size_t nb = it == named_b.end() ? 0 : it->second.size();
      for (std::size_t k = 0; k < list.size(); ++k) {
        if (k < nb) {
          pairs.emplace_back(list[k], it->second[k]);
        } else {
          out.only_in_a.push_back(list[k]);
        }
      }
      for (std::size_t k = list.size(); k < nb; ++k) out.only_in_b.push_back(it->second[k]);
    }
    for (const auto& [name, list] : named_b) {
      if (!named_a.count(name)) out.only_in_b.insert(out.only_in_b.end(), list.begin(), list.end());
    }
  }
  for (const auto& [ea, eb] : pairs) {
    auto da = load_episode(a, ea.id);
    if (!da) return da.status().with_context("A: episode " + ea.name);
    auto db = load_episode(b, eb.id);
    if (!db) return db.status().with_context("B: episode " + eb.name);
    out.pairs.push_back(diff_episodes(*da, *db, options));
  }
  return out;
}

}  // namespace cramq::report
