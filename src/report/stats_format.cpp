// The stats as a terminal table and as JSON.
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cramq/report/stats.h"

namespace cramq::report {

std::string format_stats_text(const StatsReport& r) {
  std::ostringstream s;
  std::size_t width = 4;
  for (const DurationStats& d : r.durations) width = std::max(width, d.name.size());
  s << std::left << std::setw(static_cast<int>(width)) << "task" << std::right << std::setw(8) << "n"
    << std::setw(9) << "episodes" << std::setw(11) << "min" << std::setw(11) << "q1" << std::setw(11)
    << "median" << std::setw(11) << "q3" << std::setw(11) << "max" << std::setw(8) << "failed"
    << "\n";
  for (const DurationStats& d : r.durations) {
    s << std::left << std::setw(static_cast<int>(width)) << d.name << std::right << std::setw(8) << d.count
      << std::setw(9) << d.episodes;
    for (TimeNs t : {d.min, d.q1, d.median, d.q3, d.max})
      s << std::setw(11) << (d.count ? format_time(t) : "-");
    s << std::setw(8) << d.failed << "\n";
  }
  s << "\nfailures";
  if (r.classes.empty()) s << ": none";
  s << "\n";
  for (std::size_t k = 0; k < r.classes.size(); ++k) {
    std::size_t with = 0;
    for (const EpisodeFailures& e : r.episodes) with += e.counts[k] > 0 ? 1 : 0;
    s << "  " << r.classes[k] << ": " << r.class_totals[k] << " in " << with << " of " << r.episodes.size()
      << " episodes\n";
  }
  return s.str();
}

std::string format_stats_json(const StatsReport& r) {
  nlohmann::ordered_json j;
  j["durations"] = nlohmann::ordered_json::array();
  for (const DurationStats& d : r.durations) {
    nlohmann::ordered_json o;
    o["name"] = d.name;
    o["count"] = d.count;
    o["episodes"] = d.episodes;
    o["failed"] = d.failed;
    o["never_ended"] = d.never_ended;
    o["min_ns"] = d.min;
    o["q1_ns"] = d.q1;
    o["median_ns"] = d.median;
    o["q3_ns"] = d.q3;
    o["max_ns"] = d.max;
    o["mean_ns"] = d.mean;
    j["durations"].push_back(std::move(o));
  }
  j["classes"] = r.classes;
  j["episodes"] = nlohmann::ordered_json::array();
  for (const EpisodeFailures& e : r.episodes) {
    nlohmann::ordered_json o;
    o["name"] = e.episode;
    o["uuid"] = e.uuid;
    o["source"] = e.source;
    o["tasks"] = e.tasks;
    o["outcome"] = e.outcome;
    o["failures"] = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < r.classes.size(); ++k) {
      if (e.counts[k] > 0) o["failures"][r.classes[k]] = e.counts[k];
    }
    j["episodes"].push_back(std::move(o));
  }
  // Episode names and sources come from files: invalid UTF-8 is replaced, never thrown about.
  return j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace cramq::report
