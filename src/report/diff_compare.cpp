// diff_episodes: walks two task trees in step (diff_groups.h), then compares goals and final occasions.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

#include "cramq/report/diff.h"
#include "diff_groups.h"

namespace cramq::report {
namespace {

std::string plural(std::size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

std::string outcome_or_unknown(const TaskRow& t) {
  return t.outcome.empty() ? "unknown" : t.outcome;
}

class Walker {
 public:
  Walker(const EpisodeData& a, const EpisodeData& b, const DiffOptions& options, std::vector<Difference>& out)
      : a_(a), b_(b), options_(options), out_(out) {}

  void walk(const std::vector<std::size_t>& sib_a, const std::vector<std::size_t>& sib_b,
            const std::string& path) {
    const std::vector<LogicalTask> ga = group_siblings(a_, sib_a);
    const std::vector<LogicalTask> gb = group_siblings(b_, sib_b);
    std::map<std::string, std::size_t> b_by_segment;
    for (std::size_t j = 0; j < gb.size(); ++j) b_by_segment.emplace(gb[j].segment(), j);

    std::vector<std::size_t> partner_of_a(ga.size(), kNoOwner), partner_of_b(gb.size(), kNoOwner);
    for (std::size_t i = 0; i < ga.size(); ++i) {
      auto it = b_by_segment.find(ga[i].segment());
      if (it == b_by_segment.end()) continue;
      partner_of_a[i] = it->second;
      partner_of_b[it->second] = i;
    }
    // Unmatched recovery tasks belong to their owner's retries entry.
    std::map<std::size_t, std::vector<std::string>> extra_recovery_a, extra_recovery_b;  // owner -> keys
    for (std::size_t i = 0; i < ga.size(); ++i) {
      if (partner_of_a[i] != kNoOwner) continue;
      if (ga[i].recovery) {
        extra_recovery_a[ga[i].owner].push_back(ga[i].key);
      } else {
        unmatched(DiffCategory::kMissing, a_, ga[i], path);
      }
    }
    for (std::size_t j = 0; j < gb.size(); ++j) {
      if (partner_of_b[j] != kNoOwner) continue;
      if (gb[j].recovery) {
        extra_recovery_b[gb[j].owner].push_back(gb[j].key);
      } else {
        unmatched(DiffCategory::kAdded, b_, gb[j], path);
      }
    }
    for (std::size_t i = 0; i < ga.size(); ++i) {
      const std::size_t j = partner_of_a[i];
      if (j == kNoOwner) continue;
      const std::string own_path = path + "/" + ga[i].segment();
      compare(ga[i], gb[j], own_path, extra_recovery_a[i], extra_recovery_b[j]);
      walk(a_.tasks[ga[i].last()].children, b_.tasks[gb[j].last()].children, own_path);
    }
  }

 private:
  void unmatched(DiffCategory category, const EpisodeData& e, const LogicalTask& g, const std::string& path) {
    const TaskRow& last = e.tasks[g.last()];
    Difference d;
    d.category = category;
    d.subject = path + "/" + g.segment();
    std::string value = outcome_or_unknown(last);
    if (g.attempts.size() > 1) value += " after " + plural(g.attempts.size(), "attempt");
    (category == DiffCategory::kAdded ? d.b : d.a) = value;
    std::size_t subtasks = 0;
    std::map<std::string, int> classes;
    for (std::size_t t : g.attempts) {
      subtasks += count_subtree(e, t) - 1;
      collect_failures(e, t, true, classes);
    }
    if (subtasks > 0) d.detail = plural(subtasks, "subtask");
    for (const auto& [cls, n] : classes) {
      d.detail += (d.detail.empty() ? "" : ", ") + cls + (n > 1 ? " x" + std::to_string(n) : "");
    }
    out_.push_back(std::move(d));
  }

  static std::size_t count_subtree(const EpisodeData& e, std::size_t root) {
    std::size_t n = 0;
    std::vector<std::size_t> stack{root};
    while (!stack.empty()) {
      const std::size_t t = stack.back();
      stack.pop_back();
      ++n;
      stack.insert(stack.end(), e.tasks[t].children.begin(), e.tasks[t].children.end());
    }
    return n;
  }

  static void collect_failures(const EpisodeData& e, std::size_t root, bool subtree,
                               std::map<std::string, int>& out) {
    std::vector<std::size_t> stack{root};
    while (!stack.empty()) {
      const std::size_t t = stack.back();
      stack.pop_back();
      for (std::size_t f : e.tasks[t].failures) ++out[e.failures[f].failure_class];
      if (subtree) stack.insert(stack.end(), e.tasks[t].children.begin(), e.tasks[t].children.end());
    }
  }

  // The failures a logical task accounts for: its last attempt's own, and everything raised in the
  // subtrees of the earlier attempts (those subtrees are not aligned further).
  static std::map<std::string, int> failure_bag(const EpisodeData& e, const LogicalTask& g) {
    std::map<std::string, int> bag;
    for (std::size_t k = 0; k + 1 < g.attempts.size(); ++k) collect_failures(e, g.attempts[k], true, bag);
    collect_failures(e, g.last(), false, bag);
    return bag;
  }

  void compare(const LogicalTask& ga, const LogicalTask& gb, const std::string& path,
               const std::vector<std::string>& recovery_a, const std::vector<std::string>& recovery_b) {
    const TaskRow& la = a_.tasks[ga.last()];
    const TaskRow& lb = b_.tasks[gb.last()];
    if (la.outcome != lb.outcome) {
      out_.push_back({DiffCategory::kOutcome, path, outcome_or_unknown(la), outcome_or_unknown(lb), ""});
    }

    const auto bag_a = failure_bag(a_, ga);
    const auto bag_b = failure_bag(b_, gb);
    std::set<std::string> classes;
    for (const auto& [cls, n] : bag_a) classes.insert(cls);
    for (const auto& [cls, n] : bag_b) classes.insert(cls);
    for (const std::string& cls : classes) {
      const int na = bag_a.count(cls) ? bag_a.at(cls) : 0;
      const int nb = bag_b.count(cls) ? bag_b.at(cls) : 0;
      if (na == nb) continue;
      const char* what = na == 0 ? "new" : nb == 0 ? "gone" : nb > na ? "more" : "fewer";
      out_.push_back(
          {DiffCategory::kFailures, path, std::to_string(na), std::to_string(nb), cls + " " + what});
    }

    if (ga.attempts.size() != gb.attempts.size() || !recovery_a.empty() || !recovery_b.empty()) {
      Difference d{DiffCategory::kRetries, path, plural(ga.attempts.size(), "attempt"),
                   plural(gb.attempts.size(), "attempt"), ""};
      auto list = [](const std::vector<std::string>& keys) {
        std::string s;
        for (const std::string& k : keys) s += (s.empty() ? "" : ", ") + k;
        return s;
      };
      if (!recovery_a.empty()) d.detail += "recovery only in A: " + list(recovery_a);
      if (!recovery_b.empty())
        d.detail += std::string(d.detail.empty() ? "" : "; ") + "recovery only in B: " + list(recovery_b);
      out_.push_back(std::move(d));
    }

    const TimeNs end_a = la.t_end, end_b = lb.t_end;
    if (end_a != kOpenEnd && end_b != kOpenEnd) {
      const TimeNs da = end_a - a_.tasks[ga.first()].t_start;
      const TimeNs db = end_b - b_.tasks[gb.first()].t_start;
      const TimeNs delta = std::llabs(db - da);
      if (delta > options_.duration_min &&
          static_cast<double>(delta) > options_.duration_ratio * static_cast<double>(da)) {
        std::string detail = (db > da ? "+" : "-") + format_time(delta);
        if (da > 0) {
          const long percent = std::lround(100.0 * static_cast<double>(db - da) / static_cast<double>(da));
          detail += " (" + std::string(percent >= 0 ? "+" : "") + std::to_string(percent) + "%)";
        }
        out_.push_back({DiffCategory::kDuration, path, format_time(da), format_time(db), detail});
      }
    }
  }

  const EpisodeData& a_;
  const EpisodeData& b_;
  const DiffOptions& options_;
  std::vector<Difference>& out_;
};

// goal -> achieved (some task with it ended Done); a goal that is only attempted maps to false.
std::map<std::string, bool> goals(const EpisodeData& e) {
  std::map<std::string, bool> out;
  for (const TaskRow& t : e.tasks) {
    if (t.goal.empty()) continue;
    out[t.goal] = out[t.goal] || t.outcome == "Done";
  }
  return out;
}

void compare_goals(const EpisodeData& a, const EpisodeData& b, std::vector<Difference>& out) {
  const auto ga = goals(a);
  const auto gb = goals(b);
  std::set<std::string> all;
  for (const auto& [g, ok] : ga) all.insert(g);
  for (const auto& [g, ok] : gb) all.insert(g);
  auto state = [](const std::map<std::string, bool>& m, const std::string& g) -> std::string {
    auto it = m.find(g);
    if (it == m.end()) return "not attempted";
    return it->second ? "achieved" : "not achieved";
  };
  for (const std::string& g : all) {
    const bool in_a = ga.count(g) && ga.at(g);
    const bool in_b = gb.count(g) && gb.at(g);
    if (in_a != in_b) out.push_back({DiffCategory::kGoals, g, state(ga, g), state(gb, g), ""});
  }
}

void compare_occasions(const EpisodeData& a, const EpisodeData& b, std::vector<Difference>& out) {
  const auto oa = a.occasions_at_end();
  const auto ob = b.occasions_at_end();
  std::vector<std::string> only_a, only_b;
  std::set_difference(oa.begin(), oa.end(), ob.begin(), ob.end(), std::back_inserter(only_a));
  std::set_difference(ob.begin(), ob.end(), oa.begin(), oa.end(), std::back_inserter(only_b));
  for (const std::string& o : only_a)
    out.push_back({DiffCategory::kOccasions, o, "holds", "does not hold", ""});
  for (const std::string& o : only_b)
    out.push_back({DiffCategory::kOccasions, o, "does not hold", "holds", ""});
}

}  // namespace

std::size_t EpisodeDiff::count(DiffCategory category) const {
  return static_cast<std::size_t>(std::count_if(differences.begin(), differences.end(),
                                                [&](const Difference& d) { return d.category == category; }));
}

EpisodeDiff diff_episodes(const EpisodeData& a, const EpisodeData& b, const DiffOptions& options) {
  EpisodeDiff diff;
  diff.a = a.info;
  diff.b = b.info;
  Walker(a, b, options, diff.differences).walk(a.roots, b.roots, "");
  compare_goals(a, b, diff.differences);
  compare_occasions(a, b, diff.differences);
  std::stable_sort(diff.differences.begin(), diff.differences.end(),
                   [](const Difference& x, const Difference& y) { return x.category < y.category; });
  return diff;
}

}  // namespace cramq::report
