// render_timeline_html: the interactive page of one episode. The markup is complete without the
// script (rows, bars and marks carry their times as data attributes and CSS percentages of the time
// axis); the script (timeline_page_assets.cpp) adds folding, zoom/pan, the tick marks of the visible
// range, hover details and the highlighting of failure routes and findings.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include "cramq/report/timeline.h"
#include "timeline_map.h"
#include "timeline_page_assets.h"
#include "xml_text.h"

namespace cramq::report {
namespace {

std::string label_of(const TaskRow& t) {
  return t.goal.empty() ? t.name : t.name + " " + t.goal;
}

// A task row's element id: its path, so that `page.html#task:set-table/transport#2/grasp` names a bar
// that no re-import renumbers.
std::string row_anchor(const TaskRow& t) {
  return "task:" + (t.path.empty() ? std::to_string(t.id) : t.path);
}

// `id` as a URL fragment: the characters a fragment may hold kept, the rest (`#`, `%`, space, quotes,
// non-ASCII bytes) percent-encoded, which browsers decode before they look the id up.
std::string fragment(const std::string& id) {
  static const char* kHex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : id) {
    if (std::isalnum(c) || std::strchr("-._~/:!$&'()*+,;=@?", c) != nullptr) {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

std::string join_ids(const std::vector<std::int64_t>& ids) {
  std::string out;
  for (std::int64_t id : ids) out += (out.empty() ? "" : " ") + std::to_string(id);
  return out;
}

class Page {
 public:
  Page(const EpisodeData& e, const std::vector<TimelineCheck>& checks, const TimelineOptions& options)
      : e_(e), checks_(checks), options_(options), routes_(failure_routes(e)) {
    end_ = std::max<TimeNs>(e.info.duration, 1);
    for (const TaskRow& t : e.tasks) {
      end_ = std::max(end_, t.t_start);
      if (t.t_end != kOpenEnd) end_ = std::max(end_, t.t_end);
    }
    for (const FailureRow& f : e.failures) end_ = std::max(end_, f.t);
    for (std::size_t i = 0; i < e.tasks.size(); ++i) index_.emplace(e.tasks[i].id, i);
    std::vector<std::int64_t> highlighted;
    for (const TimelineCheck& c : checks) {
      for (const TimelineFinding& f : c.findings) {
        highlighted.insert(highlighted.end(), f.tasks.begin(), f.tasks.end());
        for (std::int64_t task : f.tasks) findings_on_task_[task].push_back(&f);
      }
    }
    open_ = initially_open(e, highlighted);
    for (const FailureRoute& r : routes_) {
      for (std::size_t k = 1; k < r.route.size(); ++k) passing_[r.route[k]].push_back(&r);
      if (r.retry != kNoTask) retries_[r.retry].push_back(&r);
    }
  }

  std::string render() {
    const std::string title = e_.info.name.empty() ? e_.info.uuid : e_.info.name;
    s_ << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>cramq timeline: "
       << xml_escape(title) << "</title><style>" << kTimelinePageStyle << "</style></head><body>\n";
    header(title);
    s_ << "<div id=\"tl\" data-end=\"" << end_ << "\" data-duration=\"" << e_.info.duration
       << "\" data-integrity=\"" << xml_escape(e_.info.integrity) << "\">\n";
    toolbar();
    s_ << "<div id=\"body\"><div id=\"grid\"></div>\n";
    findings_lane();
    s_ << "<div id=\"tasks\">\n";
    for (std::size_t i : depth_first()) task_row(i);
    s_ << "</div>\n";
    occasions();
    s_ << "</div></div>\n";
    checks();
    s_ << "<h2>Robot path</h2>\n<div id=\"map-box\">" << render_path_map(e_, routes_) << "</div>\n";
    s_ << "<div id=\"detail\" hidden><button id=\"detail-close\" title=\"close\">&#215;</button><pre "
          "id=\"detail-text\"></pre></div>\n<div id=\"tip\"></div>\n";
    s_ << "<pre id=\"render-check\"></pre><pre id=\"js-errors\"></pre><pre id=\"selftest\"></pre>\n<script>"
       << kTimelinePageScript << "</script>\n</body></html>\n";
    return s_.str();
  }

 private:
  std::string pct(TimeNs t) const {
    char buffer[32];
    const double v = static_cast<double>(std::clamp<TimeNs>(t, 0, end_)) / static_cast<double>(end_) * 100.0;
    std::snprintf(buffer, sizeof buffer, "%.4f%%", v);
    return buffer;
  }
  TimeNs end_of(const TaskRow& t) const { return t.t_end == kOpenEnd ? end_ : t.t_end; }

  std::vector<std::size_t> depth_first() const {
    std::vector<std::size_t> order;
    std::vector<std::size_t> stack(e_.roots.rbegin(), e_.roots.rend());
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      order.push_back(i);
      const auto& ch = e_.tasks[i].children;
      stack.insert(stack.end(), ch.rbegin(), ch.rend());
    }
    return order;
  }

  std::size_t subtree_size(std::size_t i) const {
    std::size_t n = 0;
    std::vector<std::size_t> stack(e_.tasks[i].children);
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      ++n;
      stack.insert(stack.end(), e_.tasks[c].children.begin(), e_.tasks[c].children.end());
    }
    return n;
  }

  void header(const std::string& title) {
    std::size_t fate_count[3] = {0, 0, 0};
    for (const FailureRoute& r : routes_) fate_count[static_cast<int>(r.fate)] += 1;
    s_ << "<h1>" << xml_escape(title) << "</h1>\n<div class=\"meta\">episode " << xml_escape(e_.info.uuid);
    if (!e_.info.scenario.empty()) s_ << ", scenario " << xml_escape(e_.info.scenario);
    s_ << ", duration " << format_time(e_.info.duration) << ", " << e_.tasks.size() << " tasks, "
       << e_.failures.size() << " failures (" << fate_count[0] << " recovered, " << fate_count[1] << " fatal";
    if (fate_count[2] > 0) s_ << ", " << fate_count[2] << " unresolved";
    s_ << "), log " << xml_escape(e_.info.integrity);
    if (!e_.info.source_file.empty()) s_ << " (" << xml_escape(e_.info.source_file) << ")";
    s_ << "</div>\n";
    if (e_.info.integrity == "complete") return;
    std::size_t never_ended = 0;
    for (const TaskRow& t : e_.tasks) never_ended += t.t_end == kOpenEnd ? 1 : 0;
    s_ << "<div class=\"integrity " << xml_escape(e_.info.integrity) << "\" id=\"integrity\"><b>";
    if (e_.info.integrity == "truncated") {
      s_ << "Truncated log.</b> The recording stops at " << format_time(e_.info.duration)
         << " (the file ends without its summary: the robot or the recorder stopped).";
    } else {
      s_ << "Damaged log.</b> The reader dropped " << e_.info.chunks_dropped << " chunks ("
         << e_.info.bytes_dropped << " bytes, " << e_.info.events_dropped
         << " events); what is drawn is what could be read.";
    }
    s_ << " " << never_ended << (never_ended == 1 ? " task never ended" : " tasks never ended")
       << ": drawn hatched up to the end of the log, outcome unknown. The dashed line marks where the log "
          "ends."
       << "</div>\n";
  }

  void toolbar() {
    s_ << "<div id=\"sticky\"><div id=\"toolbar\">"
          "<button id=\"zoom-in\" title=\"zoom in (+)\">+</button>"
          "<button id=\"zoom-out\" title=\"zoom out (-)\">&#8722;</button>"
          "<button id=\"zoom-fit\" title=\"whole episode (0)\">fit</button> "
          "<button id=\"fold-default\" title=\"failed branches open, successful ones "
          "folded\">failures</button>"
          "<button id=\"unfold-all\">unfold all</button><button id=\"fold-all\">fold all</button> "
          "<button id=\"next-failure\" title=\"fatal failures first, then the recovered ones\">next "
          "failure &#9656;</button>"
          "<span id=\"view-range\"></span><span class=\"hint\">ctrl+wheel or wheel on the axis: zoom; drag: "
          "pan; double-click a bar: zoom to it; click a failure or finding: its route or evidence</span>"
          "</div>\n<div class=\"legend\"><span class=\"sw o-Done\"></span>Done<span class=\"sw "
          "o-Failed\"></span>"
          "Failed<span class=\"sw o-Evaporated\"></span>Evaporated<span class=\"sw o-unknown\"></span>never "
          "ended / unknown <span class=\"fmark-l fatal\">&#10006;</span>fatal failure <span class=\"fmark-l "
          "recovered\">&#10006;</span>recovered failure <span class=\"rmark-l\">&#9650;</span>failure passed "
          "up <span class=\"retry-l\">&#8635;</span>retry that recovered it <span "
          "class=\"dmark-l\">&#9670;</span>check finding</div>\n"
          "<div id=\"axis\" class=\"row\"><div class=\"label\">time</div><div class=\"track\" "
          "id=\"axis-track\"></div></div></div>\n";
  }

  void findings_lane() {
    std::size_t n = 0;
    for (const TimelineCheck& c : checks_) n += c.findings.size();
    if (n == 0) return;
    s_ << "<div class=\"row lane-findings\"><div class=\"label\" data-tip=\"check findings with a time\">"
       << n << " findings</div><div class=\"track\"><div class=\"lane\">";
    std::size_t k = 0;
    for (const TimelineCheck& c : checks_) {
      for (const TimelineFinding& f : c.findings) {
        ++k;
        if (f.t < 0) continue;
        s_ << "<span class=\"dmark" << (f.accepted ? " accepted" : "") << "\" data-finding=\"" << k
           << "\" style=\"left:" << pct(f.t) << "\" data-tip=\"" << xml_escape(f.text) << "\">&#9670;</span>";
      }
    }
    s_ << "</div></div></div>\n";
  }

  std::string task_tip(const TaskRow& t, std::size_t kids) const {
    std::string tip = label_of(t);
    tip += "\n" + format_time(t.t_start) + " - " +
           (t.t_end == kOpenEnd ? "never ended (the log stops)" : format_time(t.t_end)) + ", outcome " +
           (t.outcome.empty() ? std::string("unknown") : t.outcome);
    if (kids > 0) tip += "\n" + std::to_string(kids) + " subtasks";
    for (std::size_t f : t.failures)
      tip += "\nraised " + e_.failures[f].failure_class + " at " + format_time(e_.failures[f].t);
    return tip;
  }

  std::string story(const FailureRoute& r) const {
    const FailureRow& f = e_.failures[r.failure];
    std::string out = f.failure_class + " at " + format_time(f.t);
    if (r.route.empty()) return out + ", raised by a task not in this episode";
    out += ", raised by " + label_of(e_.tasks[r.route[0]]);
    if (r.route.size() > 1) {
      out += "\nwent up through:";
      for (std::size_t k = 1; k < r.route.size(); ++k) {
        const TaskRow& t = e_.tasks[r.route[k]];
        out +=
            "\n  " + label_of(t) + " (" + (t.outcome.empty() ? std::string("never ended") : t.outcome) + ")";
      }
    }
    switch (r.fate) {
      case FailureFate::kRecovered:
        if (r.retry != kNoTask) {
          const TaskRow& t = e_.tasks[r.retry];
          out += "\nrecovered by a retry: " + label_of(t) + ", " + format_time(t.t_start) + " - " +
                 format_time(t.t_end) + " Done";
        } else {
          out += "\nrecovered: " + label_of(e_.tasks[r.handler]) + " handled it and went on";
        }
        break;
      case FailureFate::kFatal:
        out += "\nfatal: the top-level task " + label_of(e_.tasks[r.route.back()]) + " failed with it";
        break;
      case FailureFate::kUnresolved:
        out += "\nunresolved: " + label_of(e_.tasks[r.route.back()]) + " never ended (the log stops)";
        break;
    }
    return out;
  }

  void task_row(std::size_t i) {
    const TaskRow& t = e_.tasks[i];
    const std::size_t kids = subtree_size(i);
    const std::string outcome = t.outcome.empty() ? "unknown" : t.outcome;
    const std::string tip = task_tip(t, kids);
    s_ << "<div class=\"row\" data-task=\"" << t.id << "\" id=\"" << xml_escape(row_anchor(t))
       << "\" data-parent=\"" << t.parent << "\" data-depth=\"" << t.depth << "\" data-kids=\"" << kids
       << "\" data-open=\"" << (open_[i] ? 1 : 0) << "\" data-open0=\"" << (open_[i] ? 1 : 0)
       << "\"><div class=\"label\" style=\"padding-left:" << 4 + 14 * t.depth << "px\" data-tip=\""
       << xml_escape(tip) << "\">";
    s_ << (kids > 0 ? "<span class=\"tog\"></span>" : "<span class=\"tog-none\"></span>");
    s_ << "<span class=\"name\">" << xml_escape(t.name) << "</span>";
    if (!t.goal.empty()) s_ << " <span class=\"goal\">" << xml_escape(t.goal) << "</span>";
    if (kids > 0) s_ << " <span class=\"kids\">+" << kids << "</span>";
    s_ << "</div><div class=\"track\"><div class=\"lane\">";
    const TimeNs end = end_of(t);
    s_ << "<div class=\"bar o-" << xml_escape(outcome) << (t.t_end == kOpenEnd ? " open-end" : "")
       << "\" data-t0=\"" << t.t_start << "\" data-t1=\"" << end << "\" style=\"left:" << pct(t.t_start)
       << ";width:" << pct(std::max<TimeNs>(end - t.t_start, 0)) << "\" data-tip=\"" << xml_escape(tip)
       << "\"></div>";
    for (std::size_t f : t.failures) {
      const FailureRoute& r = routes_[f];
      std::vector<std::int64_t> route_ids;
      for (std::size_t k : r.route) route_ids.push_back(e_.tasks[k].id);
      const std::string text = story(r);
      s_ << "<span class=\"fmark " << fate_name(r.fate) << "\" data-failure=\"" << e_.failures[f].id
         << "\" data-route=\"" << join_ids(route_ids) << "\" data-retry=\""
         << (r.retry == kNoTask ? 0 : e_.tasks[r.retry].id) << "\" data-handler=\""
         << (r.handler == kNoTask ? 0 : e_.tasks[r.handler].id) << "\" style=\"left:" << pct(e_.failures[f].t)
         << "\" data-tip=\"" << xml_escape(text) << "\">&#10006;</span>";
    }
    if (auto it = passing_.find(i); it != passing_.end()) {
      for (const FailureRoute* r : it->second) {
        const FailureRow& f = e_.failures[r->failure];
        s_ << "<span class=\"rmark " << fate_name(r->fate) << "\" data-failure=\"" << f.id
           << "\" style=\"left:" << pct(end) << "\" data-tip=\""
           << xml_escape(f.failure_class + " from " + label_of(e_.tasks[r->route[0]]) + " at " +
                         format_time(f.t) + " went up through " + t.name)
           << "\">&#9650;</span>";
      }
    }
    if (auto it = retries_.find(i); it != retries_.end()) {
      for (const FailureRoute* r : it->second) {
        const FailureRow& f = e_.failures[r->failure];
        s_ << "<span class=\"retry\" data-failure=\"" << f.id << "\" style=\"left:" << pct(t.t_start)
           << "\" data-tip=\""
           << xml_escape("retry: recovered " + f.failure_class + " at " + format_time(f.t) + " of " +
                         label_of(e_.tasks[r->route.back()]))
           << "\">&#8635;</span>";
      }
    }
    if (auto it = findings_on_task_.find(t.id); it != findings_on_task_.end()) {
      for (const TimelineFinding* f : it->second) {
        const TimeNs at = f->t >= t.t_start && f->t <= end ? f->t : t.t_start;
        s_ << "<span class=\"dmark\" style=\"left:" << pct(at) << "\" data-tip=\"" << xml_escape(f->text)
           << "\">&#9670;</span>";
      }
    }
    s_ << "</div></div></div>\n";
  }

  void occasions() {
    std::vector<std::string> lanes;
    std::map<std::string, std::vector<const OccasionInterval*>> by_term;
    for (const OccasionInterval& o : e_.occasions) {
      auto& list = by_term[o.term];
      if (list.empty()) lanes.push_back(o.term);
      list.push_back(&o);
    }
    if (lanes.empty()) return;
    const std::size_t shown = std::min(lanes.size(), options_.max_occasion_lanes);
    s_ << "<div class=\"row section\"><div class=\"label\">Occasions (" << lanes.size()
       << ")</div><div class=\"track\"></div></div>\n<div id=\"occasions\">\n";
    for (std::size_t l = 0; l < shown; ++l) {
      s_ << "<div class=\"row occ\"><div class=\"label\" data-tip=\"" << xml_escape(lanes[l]) << "\">"
         << xml_escape(lanes[l]) << "</div><div class=\"track\"><div class=\"lane\">";
      for (const OccasionInterval* o : by_term[lanes[l]]) {
        const TimeNs end = o->t_end == kOpenEnd ? end_ : std::min(o->t_end, end_);
        const std::string tip = o->term + "\n" + format_time(o->t_begin) + " - " +
                                (o->t_end == kOpenEnd ? std::string("end") : format_time(o->t_end));
        s_ << "<div class=\"obar\" data-t0=\"" << o->t_begin << "\" data-t1=\"" << end
           << "\" style=\"left:" << pct(o->t_begin) << ";width:" << pct(std::max<TimeNs>(end - o->t_begin, 0))
           << "\" data-tip=\"" << xml_escape(tip) << "\"></div>";
      }
      s_ << "</div></div></div>\n";
    }
    if (lanes.size() > shown)
      s_ << "<div class=\"row more\"><div class=\"label\">... " << lanes.size() - shown
         << " more occasions not shown</div><div class=\"track\"></div></div>\n";
    s_ << "</div>\n";
  }

  void checks() {
    s_ << "<h2>Checks</h2>\n";
    if (checks_.empty()) {
      s_ << "<p>No checks were run for this page (<code>cramq timeline --check</code> or <code>cramq check "
            "--html DIR</code> include them).</p>\n";
      return;
    }
    s_ << "<table class=\"checks\"><tr><th>rule</th><th>result</th><th>findings (click one: its "
          "evidence)</th></tr>\n";
    std::size_t k = 0;
    for (const TimelineCheck& c : checks_) {
      s_ << "<tr><td>" << xml_escape(c.rule) << "</td><td class=\""
         << (c.findings.empty() ? "pass\">pass" : "fail\">fail") << "</td><td><ul>";
      for (const TimelineFinding& f : c.findings) {
        ++k;
        std::string times;
        for (TimeNs t : f.times) times += (times.empty() ? "" : " ") + std::to_string(t);
        if (f.t >= 0) times += (times.empty() ? "" : " ") + std::to_string(f.t);
        s_ << "<li class=\"finding" << (f.accepted ? " accepted" : "") << "\" data-finding=\"" << k
           << "\" data-tasks=\"" << join_ids(f.tasks) << "\" data-failures=\"" << join_ids(f.failures)
           << "\" data-times=\"" << times << "\"><span class=\"ftext\">" << xml_escape(f.text) << "</span>";
        if (const TaskRow* task = finding_task(f))
          s_ << " <a class=\"to-bar\" href=\"#" << xml_escape(fragment(row_anchor(*task))) << "\">"
             << xml_escape(row_anchor(*task).substr(5)) << "</a>";
        if (!f.why.empty())
          s_ << "<details><summary>why</summary><pre>" << xml_escape(f.why) << "</pre></details>";
        s_ << "</li>";
      }
      s_ << "</ul></td></tr>\n";
    }
    s_ << "</table>\n";
  }

  // The task a finding is about: the first task of its answer, else the task that raised its first
  // failure; null when it names neither or they are not in this episode.
  const TaskRow* finding_task(const TimelineFinding& f) const {
    std::int64_t id = 0;
    if (!f.tasks.empty()) {
      id = f.tasks.front();
    } else {
      for (const FailureRow& row : e_.failures)
        if (!f.failures.empty() && row.id == f.failures.front()) id = row.task;
    }
    auto it = index_.find(id);
    return it == index_.end() ? nullptr : &e_.tasks[it->second];
  }

  const EpisodeData& e_;
  const std::vector<TimelineCheck>& checks_;
  const TimelineOptions& options_;
  std::vector<FailureRoute> routes_;
  TimeNs end_ = 1;
  std::unordered_map<std::int64_t, std::size_t> index_;
  std::vector<bool> open_;
  std::map<std::size_t, std::vector<const FailureRoute*>> passing_;  // task index -> routes through it
  std::map<std::size_t, std::vector<const FailureRoute*>> retries_;  // task index -> routes it recovered
  std::map<std::int64_t, std::vector<const TimelineFinding*>> findings_on_task_;
  std::ostringstream s_;
};

}  // namespace

std::string render_timeline_html(const EpisodeData& e, const std::vector<TimelineCheck>& checks,
                                 const TimelineOptions& options) {
  return Page(e, checks, options).render();
}

}  // namespace cramq::report
