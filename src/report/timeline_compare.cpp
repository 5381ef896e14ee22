// render_compare_html: two episodes on one time axis, one row per logical task aligned as `cramq diff`
// aligns them (diff_groups.h), A's attempts in the upper half of the row and B's in the lower, rows
// named in a difference marked with its categories. The page uses the timeline page's stylesheet
// and script (folding, zoom, pan, hover), so it behaves like it.
#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include "cramq/report/timeline_compare.h"
#include "diff_groups.h"
#include "timeline_page_assets.h"
#include "xml_text.h"

namespace cramq::report {
namespace {

constexpr const char* kCompareStyle = R"CSS(
.bar.side-a { top: 1px; height: 7px; } .bar.side-b { top: 10px; height: 7px; }
.row.differs .label { background: #fff2c4; } .row.only-a .label { color: #a11; } .row.only-b .label { color: #176b2c; }
.badge { display: inline-block; font-size: 10px; line-height: 13px; padding: 0 4px; margin-left: 4px; border-radius: 3px;
         background: #f0c040; color: #222; } .badge.added { background: #9fd8a8; } .badge.missing { background: #f3a3a3; }
.cmark { position: absolute; transform: translateX(-50%); font-size: 9px; line-height: 9px; color: #6b0000; z-index: 2; }
.cmark.side-a { top: 0; } .cmark.side-b { top: 9px; }
.sidekey { display: inline-block; width: 26px; height: 14px; vertical-align: middle; position: relative; margin: 0 4px; }
.sidekey span { position: absolute; left: 0; right: 0; height: 6px; background: #2e8b57; }
)CSS";

struct Row {
  std::string segment;
  std::string path;
  int depth = 0;
  std::size_t parent = 0;         // 1-based row number, 0 at the top
  std::vector<std::size_t> a, b;  // attempts in A and in B
  std::vector<const Difference*> diffs;
  bool open = false;
  std::size_t kids = 0;  // rows below it
};

class Aligner {
 public:
  Aligner(const EpisodeData& a, const EpisodeData& b, const EpisodeDiff& diff) : a_(a), b_(b) {
    for (const Difference& d : diff.differences) by_subject_[d.subject].push_back(&d);
  }

  std::vector<Row> rows() {
    walk(a_.roots, b_.roots, "", 0, 0);
    // A row starts open when a row below it differs; kids counts what it folds away.
    for (std::size_t i = rows_.size(); i-- > 0;) {
      const std::size_t p = rows_[i].parent;
      if (p == 0) continue;
      rows_[p - 1].kids += 1 + rows_[i].kids;
      if (!rows_[i].diffs.empty() || rows_[i].open) rows_[p - 1].open = true;
    }
    return std::move(rows_);
  }

 private:
  TimeNs start_of(const EpisodeData& e, const LogicalTask& g) const { return e.tasks[g.first()].t_start; }

  void walk(const std::vector<std::size_t>& sib_a, const std::vector<std::size_t>& sib_b,
            const std::string& path, int depth, std::size_t parent) {
    const std::vector<LogicalTask> ga = group_siblings(a_, sib_a);
    const std::vector<LogicalTask> gb = group_siblings(b_, sib_b);
    std::map<std::string, std::size_t> b_by_segment;
    for (std::size_t j = 0; j < gb.size(); ++j) b_by_segment.emplace(gb[j].segment(), j);
    struct Entry {
      TimeNs start;
      const LogicalTask* a;
      const LogicalTask* b;
    };
    std::vector<Entry> entries;
    std::vector<bool> matched(gb.size(), false);
    for (const LogicalTask& g : ga) {
      auto it = b_by_segment.find(g.segment());
      const LogicalTask* partner = it == b_by_segment.end() ? nullptr : &gb[it->second];
      if (partner != nullptr) matched[it->second] = true;
      entries.push_back({start_of(a_, g), &g, partner});
    }
    for (std::size_t j = 0; j < gb.size(); ++j) {
      if (!matched[j]) entries.push_back({start_of(b_, gb[j]), nullptr, &gb[j]});
    }
    std::stable_sort(entries.begin(), entries.end(),
                     [](const Entry& x, const Entry& y) { return x.start < y.start; });
    for (const Entry& entry : entries) {
      Row row;
      row.segment = (entry.a ? entry.a : entry.b)->segment();
      row.path = path + "/" + row.segment;
      row.depth = depth;
      row.parent = parent;
      if (entry.a) row.a = entry.a->attempts;
      if (entry.b) row.b = entry.b->attempts;
      if (auto it = by_subject_.find(row.path); it != by_subject_.end()) row.diffs = it->second;
      rows_.push_back(std::move(row));
      const std::size_t self = rows_.size();
      static const std::vector<std::size_t> kNone;
      walk(entry.a ? a_.tasks[entry.a->last()].children : kNone,
           entry.b ? b_.tasks[entry.b->last()].children : kNone,
           path + "/" + (entry.a ? entry.a : entry.b)->segment(), depth + 1, self);
    }
  }

  const EpisodeData& a_;
  const EpisodeData& b_;
  std::map<std::string, std::vector<const Difference*>> by_subject_;
  std::vector<Row> rows_;
};

std::string title_of(const EpisodeSummary& e) {
  return (e.name.empty() ? e.uuid : e.name) + " [" + e.uuid.substr(0, 8) + "]";
}

class ComparePage {
 public:
  ComparePage(const EpisodeData& a, const EpisodeData& b, const EpisodeDiff& diff)
      : a_(a), b_(b), diff_(diff) {
    end_ = std::max<TimeNs>({a.info.duration, b.info.duration, 1});
    for (const EpisodeData* e : {&a, &b}) {
      for (const TaskRow& t : e->tasks) {
        end_ = std::max(end_, t.t_start);
        if (t.t_end != kOpenEnd) end_ = std::max(end_, t.t_end);
      }
    }
  }

  std::string render() {
    const std::vector<Row> rows = Aligner(a_, b_, diff_).rows();
    s_ << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" "
          "content=\"width=device-width, initial-scale=1\"><title>cramq timeline --compare: "
       << xml_escape(title_of(a_.info)) << " vs " << xml_escape(title_of(b_.info)) << "</title><style>"
       << kTimelinePageStyle << kCompareStyle << "</style></head><body>\n";
    s_ << "<h1>A: " << xml_escape(title_of(a_.info)) << " &#8596; B: " << xml_escape(title_of(b_.info))
       << "</h1>\n";
    s_ << "<div class=\"meta\">A " << a_.tasks.size() << " tasks, " << format_time(a_.info.duration)
       << ", log " << xml_escape(a_.info.integrity) << "; B " << b_.tasks.size() << " tasks, "
       << format_time(b_.info.duration) << ", log " << xml_escape(b_.info.integrity) << ". "
       << diff_.differences.size() << " differences";
    std::map<std::string, std::size_t> counts;
    for (const Difference& d : diff_.differences) counts[diff_category_name(d.category)] += 1;
    std::string list;
    for (const auto& entry : counts)
      list += (list.empty() ? "" : ", ") + std::to_string(entry.second) + " " + entry.first;
    if (!list.empty()) s_ << " (" << xml_escape(list) << ")";
    s_ << "; rows aligned as <code>cramq diff</code> aligns logical tasks (retries and recovery "
          "included).</div>\n";
    s_ << "<div id=\"tl\" data-end=\"" << end_ << "\" data-duration=\"" << end_
       << "\" data-integrity=\"complete\">\n";
    s_ << "<div id=\"sticky\"><div id=\"toolbar\"><button id=\"zoom-in\">+</button><button "
          "id=\"zoom-out\">&#8722;</button><button id=\"zoom-fit\">fit</button> <button id=\"fold-default\" "
          "title=\"branches with differences open\">differences</button><button id=\"unfold-all\">unfold "
          "all</button><button id=\"fold-all\">fold all</button> <span id=\"view-range\"></span><span "
          "class=\"hint\">ctrl+wheel or wheel on the axis: zoom; drag: pan; double-click a bar: zoom to "
          "it</span></div>\n<div class=\"legend\">each row: <span class=\"sidekey\"><span "
          "style=\"top:0\"></span><span style=\"top:8px\"></span>"
          "</span>A above, B below; <span class=\"sw o-Done\"></span>Done<span class=\"sw "
          "o-Failed\"></span>Failed"
          "<span class=\"sw o-Evaporated\"></span>Evaporated<span class=\"sw o-unknown\"></span>never ended "
          "<span class=\"badge\">category</span> a difference (hover the label)<span class=\"badge "
          "added\">added"
          "</span>only in B <span class=\"badge missing\">missing</span>only in A</div>\n<div id=\"axis\" "
          "class=\"row\"><div class=\"label\">time (both from their start)</div><div class=\"track\" "
          "id=\"axis-track\"></div></div></div>\n<div id=\"body\"><div id=\"grid\"></div>\n<div "
          "id=\"tasks\">\n";
    for (std::size_t i = 0; i < rows.size(); ++i) row(rows[i], i + 1);
    s_ << "</div>\n</div></div>\n<h2>Differences</h2>\n<pre class=\"differences\">";
    for (const Difference& d : diff_.differences) {
      s_ << xml_escape(std::string(diff_category_name(d.category)) + "  " + d.subject + "  " +
                       (d.a.empty() ? "-" : d.a) + " -> " + (d.b.empty() ? "-" : d.b) +
                       (d.detail.empty() ? "" : "  (" + d.detail + ")"))
         << "\n";
    }
    if (diff_.differences.empty()) s_ << "none\n";
    s_ << "</pre>\n<div id=\"detail\" hidden><button id=\"detail-close\">&#215;</button><pre "
          "id=\"detail-text\"></pre></div>\n<div id=\"tip\"></div>\n<pre id=\"render-check\"></pre><pre "
          "id=\"js-errors\"></pre><pre id=\"selftest\"></pre>\n<script>"
       << kTimelinePageScript << "</script>\n</body></html>\n";
    return s_.str();
  }

 private:
  std::string pct(TimeNs t) const {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.4f%%",
                  static_cast<double>(std::clamp<TimeNs>(t, 0, end_)) / static_cast<double>(end_) * 100.0);
    return buffer;
  }

  void bars(const EpisodeData& e, const std::vector<std::size_t>& attempts, const char* side) {
    for (std::size_t k = 0; k < attempts.size(); ++k) {
      const TaskRow& t = e.tasks[attempts[k]];
      const TimeNs end = t.t_end == kOpenEnd ? end_ : t.t_end;
      const std::string outcome = t.outcome.empty() ? "unknown" : t.outcome;
      std::string tip = std::string(side) + ": " + t.name + (t.goal.empty() ? "" : " " + t.goal);
      if (attempts.size() > 1)
        tip += " (attempt " + std::to_string(k + 1) + " of " + std::to_string(attempts.size()) + ")";
      tip += "\n" + format_time(t.t_start) + " - " +
             (t.t_end == kOpenEnd ? "never ended" : format_time(t.t_end)) + ", outcome " + outcome;
      for (std::size_t f : t.failures)
        tip += "\nraised " + e.failures[f].failure_class + " at " + format_time(e.failures[f].t);
      s_ << "<div class=\"bar side-" << (side[0] == 'A' ? 'a' : 'b') << " o-" << xml_escape(outcome)
         << (t.t_end == kOpenEnd ? " open-end" : "") << "\" data-t0=\"" << t.t_start << "\" data-t1=\"" << end
         << "\" style=\"left:" << pct(t.t_start) << ";width:" << pct(std::max<TimeNs>(end - t.t_start, 0))
         << "\" data-tip=\"" << xml_escape(tip) << "\"></div>";
      for (std::size_t f : t.failures) {
        s_ << "<span class=\"cmark side-" << (side[0] == 'A' ? 'a' : 'b')
           << "\" style=\"left:" << pct(e.failures[f].t) << "\" data-tip=\""
           << xml_escape(std::string(side) + ": " + e.failures[f].failure_class + " at " +
                         format_time(e.failures[f].t))
           << "\">&#10006;</span>";
      }
    }
  }

  void row(const Row& r, std::size_t id) {
    std::string classes = "row";
    if (!r.diffs.empty()) classes += " differs";
    if (r.b.empty()) classes += " only-a";
    if (r.a.empty()) classes += " only-b";
    std::string tip = r.path;
    for (const Difference* d : r.diffs) {
      tip += std::string("\n") + diff_category_name(d->category) + ": " + (d->a.empty() ? "-" : d->a) +
             " -> " + (d->b.empty() ? "-" : d->b) + (d->detail.empty() ? "" : " (" + d->detail + ")");
    }
    if (r.a.empty()) tip += "\nonly in B";
    if (r.b.empty()) tip += "\nonly in A";
    s_ << "<div class=\"" << classes << "\" data-task=\"" << id << "\" data-parent=\"" << r.parent
       << "\" data-depth=\"" << r.depth << "\" data-kids=\"" << r.kids << "\" data-open=\""
       << (r.open ? 1 : 0) << "\" data-open0=\"" << (r.open ? 1 : 0) << "\" data-path=\""
       << xml_escape(r.path) << "\"><div class=\"label\" style=\"padding-left:" << 4 + 14 * r.depth
       << "px\" data-tip=\"" << xml_escape(tip) << "\">"
       << (r.kids > 0 ? "<span class=\"tog\"></span>" : "<span class=\"tog-none\"></span>")
       << "<span class=\"name\">" << xml_escape(r.segment) << "</span>";
    for (const Difference* d : r.diffs) {
      const std::string category = diff_category_name(d->category);
      s_ << "<span class=\"badge " << category << "\">" << category << "</span>";
    }
    if (r.kids > 0) s_ << " <span class=\"kids\">+" << r.kids << "</span>";
    s_ << "</div><div class=\"track\"><div class=\"lane\">";
    bars(a_, r.a, "A");
    bars(b_, r.b, "B");
    s_ << "</div></div></div>\n";
  }

  const EpisodeData& a_;
  const EpisodeData& b_;
  const EpisodeDiff& diff_;
  TimeNs end_ = 1;
  std::ostringstream s_;
};

}  // namespace

std::string render_compare_html(const EpisodeData& a, const EpisodeData& b, const EpisodeDiff& diff) {
  return ComparePage(a, b, diff).render();
}

}  // namespace cramq::report
