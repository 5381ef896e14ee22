// render_timeline_html: one offline page, the SVG inline, a hover box, the episode's check results.
#include <sstream>

#include "cramq/report/timeline.h"
#include "xml_text.h"

namespace cramq::report {
namespace {

// The page's only script. It shows data-tip of the element under the pointer, and writes the SVG's
// rendered size into #render-check so that a headless browser run can tell the page rendered
// (tests/report/timeline_browser_test.cpp reads it with --dump-dom). Errors land in #js-errors.
constexpr const char* kScript = R"JS(
(function () {
  var errors = document.getElementById('js-errors');
  window.addEventListener('error', function (e) { errors.textContent += 'error: ' + e.message + '\n'; });
  var tip = document.getElementById('tip');
  document.querySelectorAll('[data-tip]').forEach(function (el) {
    el.addEventListener('mousemove', function (ev) {
      tip.textContent = el.getAttribute('data-tip');
      tip.style.display = 'block';
      tip.style.left = (ev.pageX + 14) + 'px';
      tip.style.top = (ev.pageY + 14) + 'px';
    });
    el.addEventListener('mouseleave', function () { tip.style.display = 'none'; });
  });
  var svg = document.querySelector('svg.cramq-timeline');
  var r = svg.getBoundingClientRect();
  document.getElementById('render-check').textContent =
      'svg ' + Math.round(r.width) + 'x' + Math.round(r.height) + ' tasks ' +
      svg.querySelectorAll('rect.task').length;
})();
)JS";

constexpr const char* kStyle = R"CSS(
body { font-family: "DejaVu Sans", Arial, sans-serif; margin: 16px; color: #222; }
h1 { font-size: 20px; margin: 0 0 4px 0; }
.meta { color: #555; margin-bottom: 12px; }
#tip { position: absolute; display: none; background: #fffff0; border: 1px solid #999; padding: 6px 8px;
       white-space: pre; font-size: 12px; pointer-events: none; box-shadow: 2px 2px 6px rgba(0,0,0,.2); }
table.checks { border-collapse: collapse; margin-top: 8px; }
table.checks td, table.checks th { border: 1px solid #ccc; padding: 4px 8px; text-align: left; vertical-align: top; }
.pass { color: #2e8b57; font-weight: bold; } .fail { color: #d62728; font-weight: bold; }
#render-check, #js-errors { display: none; }
)CSS";

}  // namespace

std::string render_timeline_html(const EpisodeData& e, const std::vector<TimelineCheck>& checks,
                                 const TimelineOptions& options) {
  std::ostringstream s;
  const std::string title = e.info.name.empty() ? e.info.uuid : e.info.name;
  s << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>cramq timeline: "
    << xml_escape(title) << "</title><style>" << kStyle << "</style></head><body>\n";
  s << "<h1>" << xml_escape(title) << "</h1>\n<div class=\"meta\">episode " << xml_escape(e.info.uuid);
  if (!e.info.scenario.empty()) s << ", scenario " << xml_escape(e.info.scenario);
  s << ", duration " << format_time(e.info.duration) << ", log " << xml_escape(e.info.integrity)
    << ". Hover a bar for details.</div>\n";
  s << "<div id=\"chart\">\n" << render_timeline_svg(e, options) << "</div>\n<div id=\"tip\"></div>\n";
  s << "<h2>Checks</h2>\n";
  if (checks.empty()) {
    s << "<p>No checks were run for this page (<code>cramq check --html DIR</code> includes them).</p>\n";
  } else {
    s << "<table class=\"checks\"><tr><th>rule</th><th>result</th><th>findings</th></tr>\n";
    for (const TimelineCheck& c : checks) {
      s << "<tr><td>" << xml_escape(c.rule) << "</td><td class=\""
        << (c.findings.empty() ? "pass\">pass" : "fail\">fail") << "</td><td>";
      for (const std::string& f : c.findings) s << xml_escape(f) << "<br>";
      s << "</td></tr>\n";
    }
    s << "</table>\n";
  }
  s << "<pre id=\"render-check\"></pre><pre id=\"js-errors\"></pre>\n<script>" << kScript
    << "</script>\n</body></html>\n";
  return s.str();
}

}  // namespace cramq::report
