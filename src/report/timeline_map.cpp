// The path map of the timeline page: the robot's path in the x/y plane at equal scale, with the
// places it went to named, time marks along it, a scale bar, the failures where they happened (by
// fate), and a cursor the page's script moves to the time under the pointer.
#include "timeline_map.h"

#include <cstdio>
#include <sstream>

#include "timeline_geometry.h"
#include "xml_text.h"

namespace cramq::report {
namespace {

constexpr double kWidth = 560;
constexpr double kHeight = 460;
constexpr double kMargin = 36;

std::string metres(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, v >= 1 ? "%.0f m" : "%.1f m", v);
  return buffer;
}

}  // namespace

std::string render_path_map(const EpisodeData& e, const std::vector<FailureRoute>& routes) {
  if (e.robot_path.size() < 2) return "<p>No robot path (no poses of frame <code>Robot</code>).</p>\n";
  const std::vector<PathPlace> places = path_places(e);
  double min_x = e.robot_path[0].x, max_x = min_x, min_y = e.robot_path[0].y, max_y = min_y;
  auto extend = [&](double x, double y) {
    min_x = std::min(min_x, x), max_x = std::max(max_x, x);
    min_y = std::min(min_y, y), max_y = std::max(max_y, y);
  };
  for (const PathPoint& p : e.robot_path) extend(p.x, p.y);
  for (const PathPlace& p : places) extend(p.x, p.y);
  const double span = std::max({max_x - min_x, max_y - min_y, 0.5});
  const double scale = std::min(kWidth - 2 * kMargin, kHeight - 2 * kMargin - 20) / span;
  auto px = [&](double v) { return kMargin + (v - min_x) * scale; };
  auto py = [&](double v) { return kHeight - kMargin - 20 - (v - min_y) * scale; };  // y up

  std::ostringstream s;
  s << "<svg class=\"map\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << kWidth << " " << kHeight
    << "\" font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"11\">\n";
  s << "<rect x=\"0.5\" y=\"0.5\" width=\"" << kWidth - 1 << "\" height=\"" << kHeight - 1
    << "\" fill=\"#fcfcfc\" stroke=\"#ccc\"/>\n";
  s << "<polyline class=\"robot-path\" fill=\"none\" stroke=\"#555\" stroke-width=\"1.5\" points=\"";
  for (const PathPoint& p : e.robot_path) s << svg_number(px(p.x)) << "," << svg_number(py(p.y)) << " ";
  s << "\"/>\n";

  // Time marks: a dot every tick step of the time axis, labelled with its time.
  const double seconds = static_cast<double>(e.info.duration) / 1e9;
  const double step = tick_step_seconds(seconds);
  s << "<g class=\"time-marks\" fill=\"#777\" font-size=\"9\">";
  for (double t = step; t < seconds; t += step) {
    const PathPoint* p = position_at(e.robot_path, static_cast<TimeNs>(t * 1e9));
    if (p == nullptr) continue;
    s << "<circle class=\"time-mark\" cx=\"" << svg_number(px(p->x)) << "\" cy=\"" << svg_number(py(p->y))
      << "\" r=\"2\"/><text x=\"" << svg_number(px(p->x) + 4) << "\" y=\"" << svg_number(py(p->y) - 3)
      << "\">" << svg_number(t) << "s</text>";
  }
  s << "</g>\n";

  s << "<g class=\"places\">";
  for (const PathPlace& p : places) {
    s << "<g class=\"place\" data-place=\"" << xml_escape(p.name) << "\" data-tip=\"" << xml_escape(p.name)
      << ": robot at (" << svg_number(p.x) << ", " << svg_number(p.y) << ") m, " << p.visits
      << (p.visits == 1 ? " visit" : " visits") << "\"><circle cx=\"" << svg_number(px(p.x)) << "\" cy=\""
      << svg_number(py(p.y))
      << "\" r=\"5\" fill=\"#4682b4\" fill-opacity=\"0.35\" stroke=\"#4682b4\"/><text x=\""
      << svg_number(px(p.x) + 7) << "\" y=\"" << svg_number(py(p.y) + 13)
      << "\" fill=\"#1f4e79\" font-weight=\"bold\">" << xml_escape(p.name) << "</text></g>";
  }
  s << "</g>\n";

  const PathPoint& first = e.robot_path.front();
  const PathPoint& last = e.robot_path.back();
  s << "<circle cx=\"" << svg_number(px(first.x)) << "\" cy=\"" << svg_number(py(first.y))
    << "\" r=\"5\" fill=\"#2e8b57\" data-tip=\"start, 0 s\"/>";
  s << "<rect x=\"" << svg_number(px(last.x) - 5) << "\" y=\"" << svg_number(py(last.y) - 5)
    << "\" width=\"10\" height=\"10\" fill=\"#333\" data-tip=\"end, " << xml_escape(format_time(last.t))
    << "\"/>\n";
  for (const FailureRoute& r : routes) {
    const FailureRow& f = e.failures[r.failure];
    const PathPoint* p = position_at(e.robot_path, f.t);
    if (p == nullptr) continue;
    s << "<g class=\"path-failure " << fate_name(r.fate) << "\" data-failure=\"" << f.id << "\" data-tip=\""
      << xml_escape(f.failure_class + " at " + format_time(f.t) + " (" + fate_name(r.fate) + ")")
      << "\"><path d=\"M" << svg_number(px(p->x) - 5) << " " << svg_number(py(p->y) - 5)
      << " l10 10 m0 -10 l-10 10\" stroke-width=\"2.5\"/></g>\n";
  }

  // Scale bar: a round length near a fifth of the drawn width.
  const double bar_m = nice_step(span / 5);
  const double bar_px = bar_m * scale;
  const double by = kHeight - 16;
  s << "<g class=\"scale-bar\"><path d=\"M" << kMargin << " " << by - 4 << " v4 h" << svg_number(bar_px)
    << " v-4\" fill=\"none\" stroke=\"#333\" stroke-width=\"1.5\"/><text x=\""
    << svg_number(kMargin + bar_px + 6) << "\" y=\"" << by << "\">" << metres(bar_m) << "</text></g>\n";
  s << "<text x=\"" << svg_number(kWidth - 8) << "\" y=\"" << by << "\" text-anchor=\"end\" fill=\"#777\">x "
    << svg_number(min_x) << " .. " << svg_number(max_x) << " m, y " << svg_number(min_y) << " .. "
    << svg_number(max_y) << " m</text>\n";
  s << "<circle id=\"map-cursor\" r=\"6\" fill=\"none\" stroke=\"#c0392b\" stroke-width=\"2\" "
       "visibility=\"hidden\"/>\n</svg>\n";

  // For the cursor: [ms, x, y] in map coordinates, in time order.
  s << "<script type=\"application/json\" id=\"path-data\">[";
  for (std::size_t i = 0; i < e.robot_path.size(); ++i) {
    const PathPoint& p = e.robot_path[i];
    s << (i ? "," : "") << "[" << p.t / 1000000 << "," << svg_number(px(p.x)) << "," << svg_number(py(p.y))
      << "]";
  }
  s << "]</script>\n";
  return s.str();
}

}  // namespace cramq::report
