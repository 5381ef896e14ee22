// StatsBuilder: task durations by name and failure counts by class and episode, read with plain
// SELECTs over the tasks, failures and episodes tables.
#include <algorithm>
#include <map>
#include <set>

#include "cramq/report/stats.h"
#include "cramq/store/statement.h"

namespace cramq::report {

using store::Statement;

namespace {

TimeNs quantile(const std::vector<TimeNs>& sorted, double p) {
  const double at = p * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(at);
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double f = at - static_cast<double>(lo);
  return sorted[lo] + static_cast<TimeNs>(f * static_cast<double>(sorted[hi] - sorted[lo]));
}

}  // namespace

Status StatsBuilder::add(sqlite3* db, const std::string& source) {
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < names_.size(); ++i) index.emplace(names_[i].first, i);
  {
    // A task's name as the log wrote it (the atom's functor), as the timeline labels it.
    auto s =
        Statement::make(db,
                        "SELECT COALESCE(n.functor, n.text), k.t_end - k.t_start, k.t_end IS NULL, "
                        "COALESCE(o.functor, ''), e.uuid FROM tasks k JOIN terms n ON n.term = k.name "
                        "JOIN episodes e ON e.episode = k.episode LEFT JOIN terms o ON o.term = k.outcome");
    if (!s) return s.status();
    while (s->next()) {
      const std::string name = s->column_text(0);
      auto it = index.find(name);
      if (it == index.end()) {
        it = index.emplace(name, names_.size()).first;
        names_.push_back({name, {}});
      }
      Name& n = names_[it->second].second;
      if (s->column_int(2) != 0) {
        n.never_ended += 1;
        continue;
      }
      n.durations.push_back(s->column_int(1));
      n.episodes.push_back(s->column_text(4));
      if (s->column_text(3) == "Failed") n.failed += 1;
    }
    CRAMQ_RETURN_IF_ERROR(s->status());
  }
  auto e =
      Statement::make(db,
                      "SELECT e.episode, e.name, e.uuid, (SELECT count(*) FROM tasks k WHERE k.episode = "
                      "e.episode), COALESCE((SELECT o.functor FROM tasks k JOIN terms o ON o.term = "
                      "k.outcome WHERE k.episode = e.episode AND k.parent IS NULL ORDER BY k.t_start, "
                      "k.log_id LIMIT 1), '') FROM episodes e ORDER BY e.episode");
  if (!e) return e.status();
  auto f = Statement::make(db,
                           "SELECT c.text, count(*) FROM failures f JOIN terms c ON c.term = f.class "
                           "WHERE f.episode = ? GROUP BY c.text");
  if (!f) return f.status();
  while (e->next()) {
    EpisodeFailures ep;
    ep.episode = e->column_text(1);
    ep.uuid = e->column_text(2);
    ep.source = source;
    ep.tasks = static_cast<std::size_t>(e->column_int(3));
    ep.outcome = e->column_text(4);
    std::vector<std::pair<std::string, std::size_t>> counts;
    f->reset();
    f->bind(1, e->column_int(0));
    while (f->next()) counts.emplace_back(f->column_text(0), static_cast<std::size_t>(f->column_int(1)));
    CRAMQ_RETURN_IF_ERROR(f->status());
    episodes_.emplace_back(std::move(ep), std::move(counts));
  }
  return e->status();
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
