// StatsBuilder: task durations by name and failure counts by class and episode, read with plain
// SELECTs over the tasks, failures and episodes tables.
#include <algorithm>
#include <map>
#include <set>

#include "cramq/report/stats.h"
#include "cramq/store/rows.h"

namespace cramq::report {

namespace {

TimeNs quantile(const std::vector<TimeNs>& sorted, double p) {
  const double at = p * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(at);
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double f = at - static_cast<double>(lo);
  return sorted[lo] + static_cast<TimeNs>(f * static_cast<double>(sorted[hi] - sorted[lo]));
}

}  // namespace

Status StatsBuilder::add(store::Database& db, const std::string& source) {
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < names_.size(); ++i) index.emplace(names_[i].first, i);
  // A task's name as the log wrote it (the atom's functor), as the timeline labels it.
  CRAMQ_RETURN_IF_ERROR(store::for_each_row(
      db,
      "SELECT COALESCE(n.functor, n.text), k.t_end - k.t_start, CASE WHEN k.t_end IS NULL THEN 1 ELSE 0 END, "
      "COALESCE(o.functor, ''), e.uuid FROM tasks k JOIN terms n ON n.term = k.name "
      "JOIN episodes e ON e.episode = k.episode LEFT JOIN terms o ON o.term = k.outcome",
      {}, [&](const store::Row& r) {
        const std::string name = r.text(0);
        auto it = index.find(name);
        if (it == index.end()) {
          it = index.emplace(name, names_.size()).first;
          names_.push_back({name, {}});
        }
        Name& n = names_[it->second].second;
        if (r.integer(2) != 0) {
          n.never_ended += 1;
          return Status::ok();
        }
        n.durations.push_back(r.integer(1));
        n.episodes.push_back(r.text(4));
        if (r.text(3) == "Failed") n.failed += 1;
        return Status::ok();
      }));
  // Failure counts per episode and class, in one query for all episodes.
  std::map<std::int64_t, std::vector<std::pair<std::string, std::size_t>>> counts;  // by episode id
  CRAMQ_RETURN_IF_ERROR(store::for_each_row(
      db,
      "SELECT f.episode, c.text, count(*) FROM failures f JOIN terms c ON "
      "c.term = f.class GROUP BY f.episode, c.text",
      {}, [&](const store::Row& r) {
        counts[r.integer(0)].emplace_back(r.text(1), static_cast<std::size_t>(r.integer(2)));
        return Status::ok();
      }));
  return store::for_each_row(
      db,
      "SELECT e.episode, e.name, e.uuid, (SELECT count(*) FROM tasks k WHERE k.episode = "
      "e.episode), COALESCE((SELECT o.functor FROM tasks k JOIN terms o ON o.term = "
      "k.outcome WHERE k.episode = e.episode AND k.parent IS NULL ORDER BY k.t_start, "
      "k.log_id LIMIT 1), '') FROM episodes e ORDER BY e.episode",
      {}, [&](const store::Row& r) {
        EpisodeFailures ep;
        ep.episode = r.text(1);
        ep.uuid = r.text(2);
        ep.source = source;
        ep.tasks = static_cast<std::size_t>(r.integer(3));
        ep.outcome = r.text(4);
        episodes_.emplace_back(std::move(ep), std::move(counts[r.integer(0)]));
        return Status::ok();
      });
}

StatsReport StatsBuilder::finish() {
  StatsReport r;
  std::sort(names_.begin(), names_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& entry : names_) {
    Name& n = entry.second;
    DurationStats d;
    d.name = entry.first;
    d.count = n.durations.size();
    d.failed = n.failed;
    d.never_ended = n.never_ended;
    d.episodes = std::set<std::string>(n.episodes.begin(), n.episodes.end()).size();
    if (!n.durations.empty()) {
      std::sort(n.durations.begin(), n.durations.end());
      d.min = n.durations.front();
      d.max = n.durations.back();
      d.q1 = quantile(n.durations, 0.25);
      d.median = quantile(n.durations, 0.5);
      d.q3 = quantile(n.durations, 0.75);
      double sum = 0;
      for (TimeNs t : n.durations) sum += static_cast<double>(t);
      d.mean = sum / static_cast<double>(n.durations.size());
    }
    r.durations.push_back(std::move(d));
  }
  std::set<std::string> classes;
  for (const auto& entry : episodes_) {
    for (const auto& c : entry.second) classes.insert(c.first);
  }
  r.classes.assign(classes.begin(), classes.end());
  r.class_totals.assign(r.classes.size(), 0);
  for (auto& entry : episodes_) {
    EpisodeFailures ep = std::move(entry.first);
    ep.counts.assign(r.classes.size(), 0);
    for (const auto& c : entry.second) {
      const std::size_t k = static_cast<std::size_t>(
          std::lower_bound(r.classes.begin(), r.classes.end(), c.first) - r.classes.begin());
      ep.counts[k] = c.second;
      r.class_totals[k] += c.second;
    }
    r.episodes.push_back(std::move(ep));
  }
  names_.clear();
  episodes_.clear();
  return r;
}

}  // namespace cramq::report
