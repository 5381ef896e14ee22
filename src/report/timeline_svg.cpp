// render_timeline_svg: Gantt rows for tasks, failure marks, occasion lanes, and the robot's path.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "cramq/report/timeline.h"
#include "timeline_geometry.h"
#include "xml_text.h"

namespace cramq::report {
namespace {

constexpr int kLabelWidth = 300;
constexpr int kRightMargin = 20;
constexpr int kRowHeight = 18;
constexpr int kBarHeight = 12;
constexpr int kPathPanel = 420;

std::string shorten(const std::string& s, std::size_t max) {
  return s.size() <= max ? s : s.substr(0, max - 3) + "...";
}

class Canvas {
 public:
  Canvas(const EpisodeData& e, const TimelineOptions& o) : e_(e), width_(std::max(o.width, 600)) {
    TimeNs end = std::max<TimeNs>(e.info.duration, 1);
    for (const TaskRow& t : e.tasks) {
      if (t.t_end != kOpenEnd) end = std::max(end, t.t_end);
    }
    end_ = end;
    chart_w_ = width_ - kLabelWidth - kRightMargin;
  }

  double x(TimeNs t) const {
    const TimeNs clamped = std::clamp<TimeNs>(t, 0, end_);
    return kLabelWidth + static_cast<double>(clamped) / static_cast<double>(end_) * chart_w_;
  }
  TimeNs end() const { return end_; }
  int width() const { return width_; }
  double chart_width() const { return chart_w_; }

 private:
  const EpisodeData& e_;
  int width_;
  TimeNs end_ = 1;
  double chart_w_ = 0;
};

void axis(std::ostringstream& s, const Canvas& c, int y_top, int y_bottom) {
  const double span = static_cast<double>(c.end()) / 1e9;
  const double step = tick_step_seconds(span);
  s << "<g class=\"axis\" font-size=\"10\" fill=\"#555\">\n";
  for (double t = 0; t <= span + 1e-9; t += step) {
    const double xx = c.x(static_cast<TimeNs>(t * 1e9));
    s << "<line x1=\"" << svg_number(xx) << "\" y1=\"" << y_top << "\" x2=\"" << svg_number(xx) << "\" y2=\""
      << y_bottom << "\" stroke=\"#e4e4e4\"/>";
    s << "<text x=\"" << svg_number(xx) << "\" y=\"" << y_top - 4 << "\" text-anchor=\"middle\">"
      << svg_number(t) << "s</text>\n";
  }
  s << "</g>\n";
}

std::string task_tip(const EpisodeData& e, const TaskRow& t) {
  std::string tip = t.name;
  if (!t.goal.empty()) tip += "\ngoal: " + t.goal;
  tip += "\n" + format_time(t.t_start) + " - " + (t.t_end == kOpenEnd ? "never ended" : format_time(t.t_end));
  tip += "\noutcome: " + (t.outcome.empty() ? std::string("unknown") : t.outcome);
  for (std::size_t f : t.failures)
    tip += "\nfailure: " + e.failures[f].failure_class + " at " + format_time(e.failures[f].t);
  return tip;
}

// Tasks in depth-first order, children in start order: the order of the rows.
std::vector<std::size_t> task_rows(const EpisodeData& e) {
  std::vector<std::size_t> order;
  std::vector<std::size_t> stack(e.roots.rbegin(), e.roots.rend());
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    order.push_back(i);
    const auto& ch = e.tasks[i].children;
    stack.insert(stack.end(), ch.rbegin(), ch.rend());
  }
  return order;
}

}  // namespace

const char* outcome_colour(std::string_view outcome) {
  if (outcome == "Done") return "#2e8b57";
  if (outcome == "Failed") return "#d62728";
  if (outcome == "Evaporated") return "#9e9e9e";
  return "#f0a030";
}

std::string render_timeline_svg(const EpisodeData& e, const TimelineOptions& options) {
  const Canvas c(e, options);
  const std::vector<std::size_t> rows = task_rows(e);

  // Occasion lanes: one per distinct term, in order of first appearance.
  std::vector<std::string> lanes;
  std::map<std::string, std::size_t> lane_of;
  for (const OccasionInterval& o : e.occasions) {
    if (lane_of.count(o.term)) continue;
    lane_of.emplace(o.term, lanes.size());
    lanes.push_back(o.term);
  }
  const std::size_t shown_lanes = std::min(lanes.size(), options.max_occasion_lanes);

  const int title_h = 70;
  const int tasks_top = title_h + 20;
  const int tasks_h = static_cast<int>(rows.size()) * kRowHeight;
  const int occ_top = tasks_top + tasks_h + 40;
  const int occ_h =
      static_cast<int>(shown_lanes) * kRowHeight + (lanes.size() > shown_lanes ? kRowHeight : 0);
  const int path_top = occ_top + occ_h + 40;
  const bool has_path = e.robot_path.size() >= 2;
  const int height = path_top + (has_path ? kPathPanel + 40 : 0) + 10;

  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"cramq-timeline\" width=\"" << c.width()
    << "\" height=\"" << height << "\" viewBox=\"0 0 " << c.width() << " " << height
    << "\" font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"11\">\n";
  s << "<rect x=\"0\" y=\"0\" width=\"" << c.width() << "\" height=\"" << height << "\" fill=\"#ffffff\"/>\n";
  s << "<text x=\"10\" y=\"22\" font-size=\"16\" font-weight=\"bold\">"
    << xml_escape(e.info.name.empty() ? e.info.uuid : e.info.name) << "</text>\n";
  s << "<text x=\"10\" y=\"40\" fill=\"#555\">" << xml_escape(e.info.uuid) << "  duration "
    << format_time(e.info.duration) << "  " << rows.size() << " tasks, " << e.failures.size()
    << " failures  (" << xml_escape(e.info.integrity) << ")</text>\n";

  // Legend.
  s << "<g class=\"legend\">";
  int lx = kLabelWidth;
  for (const char* outcome : {"Done", "Failed", "Evaporated", "unknown"}) {
    s << "<rect x=\"" << lx << "\" y=\"50\" width=\"14\" height=\"10\" fill=\"" << outcome_colour(outcome)
      << "\"/><text x=\"" << lx + 18 << "\" y=\"59\">" << outcome << "</text>";
    lx += 100;
  }
  s << "<path d=\"M" << lx + 2
    << " 50 l10 10 m0 -10 l-10 10\" stroke=\"#8b0000\" stroke-width=\"2\"/><text x=\"" << lx + 18
    << "\" y=\"59\">failure</text>";
  lx += 90;
  s << "<rect x=\"" << lx << "\" y=\"50\" width=\"14\" height=\"10\" fill=\"#4682b4\"/><text x=\"" << lx + 18
    << "\" y=\"59\">occasion holds</text></g>\n";

  // Tasks.
  axis(s, c, tasks_top, tasks_top + tasks_h);
  s << "<g class=\"tasks\">\n";
  std::map<std::size_t, int> row_y;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const TaskRow& t = e.tasks[rows[r]];
    const int y = tasks_top + static_cast<int>(r) * kRowHeight;
    row_y[rows[r]] = y;
    const std::string label = t.goal.empty() ? t.name : t.name + " " + t.goal;
    s << "<text x=\"" << 6 + 12 * t.depth << "\" y=\"" << y + 12 << "\">"
      << xml_escape(shorten(label, static_cast<std::size_t>(std::max(10, 46 - 2 * t.depth)))) << "</text>";
    const double x0 = c.x(t.t_start);
    const double x1 = c.x(t.t_end == kOpenEnd ? c.end() : t.t_end);
    const std::string outcome = t.outcome.empty() ? "unknown" : t.outcome;
    const std::string tip = task_tip(e, t);
    s << "<rect class=\"task\" data-task=\"" << t.id << "\" data-outcome=\"" << outcome << "\" data-tip=\""
      << xml_escape(tip) << "\" x=\"" << svg_number(x0) << "\" y=\"" << y + (kRowHeight - kBarHeight) / 2
      << "\" width=\"" << svg_number(std::max(1.0, x1 - x0)) << "\" height=\"" << kBarHeight
      << "\" rx=\"2\" fill=\"" << outcome_colour(outcome) << "\"><title>" << xml_escape(tip)
      << "</title></rect>\n";
  }
  std::map<std::int64_t, std::size_t> index_of;
  for (std::size_t i = 0; i < e.tasks.size(); ++i) index_of.emplace(e.tasks[i].id, i);
  for (const FailureRow& f : e.failures) {
    const auto found = index_of.find(f.task);
    if (found == index_of.end()) continue;
    const std::size_t index = found->second;
    const TaskRow* task = &e.tasks[index];
    const double xx = c.x(f.t);
    const int y = row_y[index] + kRowHeight / 2;
    const std::string tip = f.failure_class + " at " + format_time(f.t) + " in " + task->name;
    s << "<g class=\"failure\" data-class=\"" << xml_escape(f.failure_class) << "\" data-tip=\""
      << xml_escape(tip) << "\"><title>" << xml_escape(tip) << "</title><path d=\"M" << svg_number(xx - 5)
      << " " << y - 5 << " l10 10 m0 -10 l-10 10\" stroke=\"#8b0000\" stroke-width=\"2.5\"/>"
      << "<text x=\"" << svg_number(xx + 8) << "\" y=\"" << y + 4 << "\" fill=\"#8b0000\" font-size=\"10\">"
      << xml_escape(f.failure_class) << "</text></g>\n";
  }
  s << "</g>\n";

  // Occasions.
  s << "<text x=\"6\" y=\"" << occ_top - 12 << "\" font-weight=\"bold\">Occasions</text>\n";
  axis(s, c, occ_top, occ_top + occ_h);
  s << "<g class=\"occasions\">\n";
  for (std::size_t l = 0; l < shown_lanes; ++l) {
    s << "<text x=\"6\" y=\"" << occ_top + static_cast<int>(l) * kRowHeight + 12 << "\">"
      << xml_escape(shorten(lanes[l], 48)) << "</text>";
  }
  for (const OccasionInterval& o : e.occasions) {
    const std::size_t l = lane_of[o.term];
    if (l >= shown_lanes) continue;
    const int y = occ_top + static_cast<int>(l) * kRowHeight + (kRowHeight - kBarHeight) / 2;
    const double x0 = c.x(o.t_begin);
    const double x1 = c.x(o.t_end == kOpenEnd ? c.end() : o.t_end);
    const std::string tip = o.term + "\n" + format_time(o.t_begin) + " - " +
                            (o.t_end == kOpenEnd ? std::string("end") : format_time(o.t_end));
    s << "<rect class=\"occasion\" data-tip=\"" << xml_escape(tip) << "\" x=\"" << svg_number(x0) << "\" y=\""
      << y << "\" width=\"" << svg_number(std::max(1.0, x1 - x0)) << "\" height=\"" << kBarHeight
      << "\" fill=\"#4682b4\" fill-opacity=\"0.8\"><title>" << xml_escape(tip) << "</title></rect>\n";
  }
  if (lanes.size() > shown_lanes) {
    s << "<text x=\"6\" y=\"" << occ_top + static_cast<int>(shown_lanes) * kRowHeight + 12
      << "\" fill=\"#555\">... " << lanes.size() - shown_lanes << " more occasions not shown</text>\n";
  }
  s << "</g>\n";

  // Robot path, equal scale on both axes.
  if (has_path) {
    double min_x = e.robot_path[0].x, max_x = min_x, min_y = e.robot_path[0].y, max_y = min_y;
    for (const PathPoint& p : e.robot_path) {
      min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
      min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
    }
    const double span = std::max({max_x - min_x, max_y - min_y, 0.5});
    const double scale = (kPathPanel - 40) / span;
    const double ox = kLabelWidth + 20, oy = path_top + 20;
    auto px = [&](double v) { return ox + (v - min_x) * scale; };
    auto py = [&](double v) { return oy + (kPathPanel - 40) - (v - min_y) * scale; };  // y up
    s << "<text x=\"6\" y=\"" << path_top - 12 << "\" font-weight=\"bold\">Robot path (x/y, m)</text>\n";
    s << "<g class=\"path-panel\"><rect x=\"" << svg_number(ox - 10) << "\" y=\"" << svg_number(oy - 10)
      << "\" width=\"" << kPathPanel - 20 << "\" height=\"" << kPathPanel - 20
      << "\" fill=\"none\" stroke=\"#ccc\"/>";
    s << "<text x=\"" << svg_number(ox - 10) << "\" y=\"" << svg_number(oy + kPathPanel - 14)
      << "\" fill=\"#555\" font-size=\"10\">x " << svg_number(min_x) << " .. " << svg_number(max_x) << ", y "
      << svg_number(min_y) << " .. " << svg_number(max_y) << "</text>\n";
    s << "<polyline class=\"robot-path\" fill=\"none\" stroke=\"#333\" stroke-width=\"1.5\" points=\"";
    for (const PathPoint& p : e.robot_path) s << svg_number(px(p.x)) << "," << svg_number(py(p.y)) << " ";
    s << "\"/>\n";
    const PathPoint& first = e.robot_path.front();
    const PathPoint& last = e.robot_path.back();
    s << "<circle cx=\"" << svg_number(px(first.x)) << "\" cy=\"" << svg_number(py(first.y))
      << "\" r=\"5\" fill=\"#2e8b57\"><title>start</title></circle>";
    s << "<rect x=\"" << svg_number(px(last.x) - 5) << "\" y=\"" << svg_number(py(last.y) - 5)
      << "\" width=\"10\" height=\"10\" fill=\"#333\"><title>end</title></rect>\n";
    for (const FailureRow& f : e.failures) {
      const PathPoint* p = position_at(e.robot_path, f.t);
      if (p == nullptr) continue;
      const std::string tip = f.failure_class + " at " + format_time(f.t);
      s << "<g class=\"path-failure\"><title>" << xml_escape(tip) << "</title><path d=\"M"
        << svg_number(px(p->x) - 5) << " " << svg_number(py(p->y) - 5)
        << " l10 10 m0 -10 l-10 10\" stroke=\"#d62728\" stroke-width=\"2.5\"/></g>\n";
    }
    s << "</g>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace cramq::report
