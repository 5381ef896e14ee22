// render_stats_html: box plots of task durations (an inline SVG on a logarithmic axis, since a grasp
// takes milliseconds and a whole episode minutes) and the failure table of episodes by class.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cramq/report/stats.h"
#include "xml_text.h"

namespace cramq::report {
namespace {

constexpr double kWidth = 1000;
constexpr double kLabel = 230;
constexpr double kRight = 150;
constexpr double kRow = 22;
constexpr double kTop = 34;

std::string seconds_label(double s) {
  char buffer[32];
  if (s < 1e-3) {
    std::snprintf(buffer, sizeof buffer, "%g us", s * 1e6);
  } else if (s < 1) {
    std::snprintf(buffer, sizeof buffer, "%g ms", s * 1e3);
  } else {
    std::snprintf(buffer, sizeof buffer, "%g s", s);
  }
  return buffer;
}

constexpr const char* kStyle = R"CSS(
body { font-family: "DejaVu Sans", Arial, sans-serif; margin: 12px; color: #222; font-size: 12px; }
h1 { font-size: 19px; } h2 { font-size: 15px; margin-top: 20px; }
svg.boxes { width: 100%; height: auto; display: block; }
.box rect.iqr { fill: #9cc3e6; stroke: #1f4e79; } .box .median { stroke: #0b2a4a; stroke-width: 2.5; }
.box .whisker { stroke: #1f4e79; } .box rect.hit { fill: transparent; stroke: none; }
.box:hover rect.hit { fill: #fff3d6; } .box:hover rect.iqr { fill: #f7c873; }
table.failures { border-collapse: collapse; } table.failures td, table.failures th { border: 1px solid #ccc;
  padding: 2px 8px; text-align: right; } table.failures td:first-child, table.failures th:first-child { text-align: left; }
.o-Failed { color: #d62728; font-weight: bold; } .o-Done { color: #2e8b57; }
#js-errors { display: none; }
)CSS";

}  // namespace

std::string render_stats_html(const StatsReport& r) {
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>cramq stats</title><style>"
    << kStyle << "</style></head><body>\n<h1>Task durations and failures over " << r.episodes.size()
    << (r.episodes.size() == 1 ? " episode" : " episodes") << "</h1>\n";

  // Box plots: one row per task name with ended tasks, on a log axis over whole decades.
  std::vector<const DurationStats*> rows;
  TimeNs lo = 0, hi = 0;
  for (const DurationStats& d : r.durations) {
    if (d.count == 0) continue;
    rows.push_back(&d);
    const TimeNs positive_min = std::max<TimeNs>(d.min, 1000);  // a zero-length task is drawn at 1 us
    lo = lo == 0 ? positive_min : std::min(lo, positive_min);
    hi = std::max(hi, d.max);
  }
  s << "<h2>Duration of each task, across episodes</h2>\n<p>Box: first to third quartile, line: median, "
       "whiskers: shortest and longest. Logarithmic axis. Hover a row for its numbers.</p>\n";
  if (rows.empty()) {
    s << "<p>No task ended in these episodes.</p>\n";
  } else {
    const double d0 = std::floor(std::log10(static_cast<double>(lo) / 1e9));
    const double d1 =
        std::max(d0 + 1, std::ceil(std::log10(std::max<double>(static_cast<double>(hi), 1) / 1e9)));
    const double plot = kWidth - kLabel - kRight;
    auto x = [&](TimeNs t) {
      const double v = std::log10(std::max<double>(static_cast<double>(t), 1000) / 1e9);
      return kLabel + (std::clamp(v, d0, d1) - d0) / (d1 - d0) * plot;
    };
    const double height = kTop + static_cast<double>(rows.size()) * kRow + 10;
    s << "<svg class=\"boxes\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << kWidth << " "
      << svg_number(height) << "\" font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"11\">\n";
    for (double dec = d0; dec <= d1 + 1e-9; dec += 1) {
      for (double m : {1.0, 2.0, 5.0}) {
        const double v = dec + std::log10(m);
        if (v > d1 + 1e-9) break;
        const double xx = kLabel + (v - d0) / (d1 - d0) * plot;
        s << "<line x1=\"" << svg_number(xx) << "\" y1=\"" << kTop - 6 << "\" x2=\"" << svg_number(xx)
          << "\" y2=\"" << svg_number(height - 10) << "\" stroke=\"" << (m == 1.0 ? "#ccc" : "#eee")
          << "\"/>";
        if (m == 1.0 || d1 - d0 <= 3)
          s << "<text x=\"" << svg_number(xx) << "\" y=\"" << kTop - 10
            << "\" text-anchor=\"middle\" fill=\"#555\">" << seconds_label(std::pow(10.0, v)) << "</text>";
      }
    }
    s << "\n<text x=\"" << kWidth - 8 << "\" y=\"" << kTop - 10
      << "\" text-anchor=\"end\" fill=\"#555\">n, failed</text>\n";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const DurationStats& d = *rows[i];
      const double y = kTop + static_cast<double>(i) * kRow;
      const double mid = y + kRow / 2;
      const std::string tip = d.name + ": " + std::to_string(d.count) + " ended in " +
                              std::to_string(d.episodes) + " episodes, " + std::to_string(d.failed) +
                              " failed" +
                              (d.never_ended ? ", " + std::to_string(d.never_ended) + " never ended" : "") +
                              "\nmin " + format_time(d.min) + ", q1 " + format_time(d.q1) + ", median " +
                              format_time(d.median) + ", q3 " + format_time(d.q3) + ", max " +
                              format_time(d.max) + ", mean " + format_time(static_cast<TimeNs>(d.mean));
      s << "<g class=\"box\" data-name=\"" << xml_escape(d.name) << "\" data-median=\"" << d.median
        << "\"><title>" << xml_escape(tip) << "</title><rect class=\"hit\" x=\"0\" y=\"" << svg_number(y)
        << "\" width=\"" << kWidth << "\" height=\"" << kRow << "\"/><text x=\"6\" y=\""
        << svg_number(mid + 4) << "\">" << xml_escape(d.name) << "</text>";
      s << "<line class=\"whisker\" x1=\"" << svg_number(x(d.min)) << "\" y1=\"" << svg_number(mid)
        << "\" x2=\"" << svg_number(x(d.max)) << "\" y2=\"" << svg_number(mid) << "\"/>";
      for (TimeNs t : {d.min, d.max})
        s << "<line class=\"whisker\" x1=\"" << svg_number(x(t)) << "\" y1=\"" << svg_number(mid - 5)
          << "\" x2=\"" << svg_number(x(t)) << "\" y2=\"" << svg_number(mid + 5) << "\"/>";
      s << "<rect class=\"iqr\" x=\"" << svg_number(x(d.q1)) << "\" y=\"" << svg_number(y + 4)
        << "\" width=\"" << svg_number(std::max(1.0, x(d.q3) - x(d.q1))) << "\" height=\"" << kRow - 8
        << "\"/>";
      s << "<line class=\"median\" x1=\"" << svg_number(x(d.median)) << "\" y1=\"" << svg_number(y + 3)
        << "\" x2=\"" << svg_number(x(d.median)) << "\" y2=\"" << svg_number(y + kRow - 3) << "\"/>";
      s << "<text x=\"" << kWidth - kRight + 8 << "\" y=\"" << svg_number(mid + 4) << "\" fill=\"#555\">"
        << d.count << ", " << d.failed << "</text></g>\n";
    }
    s << "</svg>\n";
  }

  // Failures: episodes by class, shaded by count relative to the largest cell.
  s << "<h2>Failures per class and episode</h2>\n";
  if (r.classes.empty()) {
    s << "<p>No failures.</p>\n";
  } else {
    std::size_t top = 1;
    for (const EpisodeFailures& e : r.episodes)
      for (std::size_t c : e.counts) top = std::max(top, c);
    s << "<table class=\"failures\"><tr><th>episode</th><th>outcome</th><th>tasks</th>";
    for (const std::string& c : r.classes) s << "<th>" << xml_escape(c) << "</th>";
    s << "<th>all</th></tr>\n<tr><td><b>all episodes</b></td><td></td><td></td>";
    std::size_t all = 0;
    for (std::size_t t : r.class_totals) {
      s << "<td><b>" << t << "</b></td>";
      all += t;
    }
    s << "<td><b>" << all << "</b></td></tr>\n";
    for (const EpisodeFailures& e : r.episodes) {
      s << "<tr class=\"episode\" data-uuid=\"" << xml_escape(e.uuid) << "\"><td title=\""
        << xml_escape(e.uuid + " " + e.source) << "\">" << xml_escape(e.episode) << "</td><td class=\"o-"
        << xml_escape(e.outcome) << "\">" << xml_escape(e.outcome.empty() ? "unknown" : e.outcome)
        << "</td><td>" << e.tasks << "</td>";
      std::size_t sum = 0;
      for (std::size_t c : e.counts) {
        sum += c;
        char shade[48];
        std::snprintf(shade, sizeof shade, "rgba(214,39,40,%.2f)",
                      0.7 * static_cast<double>(c) / static_cast<double>(top));
        s << "<td" << (c ? std::string(" style=\"background:") + shade + "\"" : std::string()) << ">"
          << (c ? std::to_string(c) : "") << "</td>";
      }
      s << "<td>" << sum << "</td></tr>\n";
    }
    s << "</table>\n";
  }
  s << "<pre id=\"js-errors\"></pre></body></html>\n";
  return s.str();
}

}  // namespace cramq::report
