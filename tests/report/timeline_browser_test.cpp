// #16 item 6, #19 item 3: the HTML page of `cramq timeline`, made by the real CLI from a recorded
// 1,000-task episode, opened in headless Chromium. The page's own self-test (run when the URL ends in
// #selftest) folds and unfolds rows, zooms with ctrl+wheel, pans by dragging, scrolls, hovers a label,
// clicks failures and findings through dispatched DOM events and writes what the DOM then was into
// #selftest as JSON, read back with --dump-dom. The expectations are computed here from the
// database, independently of the page: which rows start visible, each failure's route, the retry
// that recovered one, each label's full text. Chromium is required: without it these tests fail
// (tools/install-deps.sh installs it).
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "common/cli_runner.h"

namespace cramq::report {
namespace {

namespace fs = std::filesystem;
using cramq::testing::run_cramq;
using cramq::testing::run_shell;
using nlohmann::json;

std::string find_chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"}) {
    if (fs::exists(p)) return p;
  }
  return "";
}

std::string unescape_html(const std::string& s) {
  static const std::pair<const char*, char> kEntities[] = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&#39;", '\''}};
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    bool replaced = false;
    for (const auto& entity : kEntities) {
      const std::size_t n = std::char_traits<char>::length(entity.first);
      if (s[i] == '&' && s.compare(i, n, entity.first) == 0) {
        out += entity.second;
        i += n - 1;
        replaced = true;
        break;
      }
    }
    if (!replaced) out += s[i];
  }
  return out;
}

// Runs chromium on page#selftest; the #selftest JSON, with the browser's stderr in `console`.
json self_test(const fs::path& dir, const fs::path& page, std::string& console) {
  const std::string chromium = find_chromium();
  if (chromium.empty()) {
    ADD_FAILURE() << "chromium is not installed (tools/install-deps.sh installs it); the timeline page "
                     "cannot be tested";
    return json();
  }
  const std::string flags =
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking"
      " --disable-component-update --disable-sync --hide-scrollbars --window-size=1400,900";
  cramq::testing::ProcessOptions options;
  options.timeout = std::chrono::seconds(90);
  const auto run = run_shell(chromium + flags + " --user-data-dir=" + (dir / "profile").string() +
                                 " --enable-logging=stderr --v=0 --dump-dom 'file://" + page.string() +
                                 "#selftest' 2>" + (dir / "stderr.txt").string(),
                             options);
  std::ifstream log(dir / "stderr.txt");
  console.assign(std::istreambuf_iterator<char>(log), std::istreambuf_iterator<char>());
  const std::string open = "<pre id=\"selftest\">";
  const auto at = run.out.find(open);
  if (at == std::string::npos) {
    ADD_FAILURE() << "no #selftest in the dumped page: " << run.describe().substr(0, 2000) << console;
    return json();
  }
  const auto end = run.out.find("</pre>", at);
  const std::string text = unescape_html(run.out.substr(at + open.size(), end - at - open.size()));
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) ADD_FAILURE() << "the self-test wrote no JSON: " << text;
  return j;
}

struct Task {
  std::int64_t id = 0, parent = 0;
  std::string label, outcome, path;
  bool ended = true;
  std::vector<std::int64_t> children;
};

// The episode's tasks read straight from the database (not through cramq's report library).
std::map<std::int64_t, Task> read_tasks(const std::string& db_path,
                                        std::map<std::int64_t, std::int64_t>& raised_by) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  std::map<std::int64_t, Task> tasks;
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(
      db,
      "SELECT k.task, COALESCE(k.parent, 0), COALESCE(n.functor, n.text) || COALESCE(' ' || g.text, ''), "
      "COALESCE(o.text, ''), k.t_end IS NOT NULL, k.path FROM tasks k JOIN terms n ON n.term = k.name "
      "LEFT JOIN terms g ON g.term = k.goal LEFT JOIN terms o ON o.term = k.outcome ORDER BY k.t_start, "
      "k.log_id",
      -1, &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW) {
    Task t;
    t.id = sqlite3_column_int64(s, 0);
    t.parent = sqlite3_column_int64(s, 1);
    t.label = reinterpret_cast<const char*>(sqlite3_column_text(s, 2));
    t.outcome = reinterpret_cast<const char*>(sqlite3_column_text(s, 3));
    t.ended = sqlite3_column_int(s, 4) != 0;
    t.path = reinterpret_cast<const char*>(sqlite3_column_text(s, 5));
    tasks[t.id] = t;
  }
  sqlite3_finalize(s);
  for (auto& entry : tasks) {
    if (entry.second.parent != 0) tasks[entry.second.parent].children.push_back(entry.first);
  }
  sqlite3_prepare_v2(db, "SELECT failure, task FROM failures", -1, &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW) raised_by[sqlite3_column_int64(s, 0)] = sqlite3_column_int64(s, 1);
  sqlite3_finalize(s);
  sqlite3_close(db);
  return tasks;
}

std::set<std::int64_t> as_set(const json& list) {
  std::set<std::int64_t> out;
  for (const json& v : list) out.insert(v.get<std::int64_t>());
  return out;
}

class TimelineBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cramq-browser-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path dir_;
};

TEST_F(TimelineBrowser, ThousandTaskEpisodeFoldsZoomsPansAndShowsFailureRoutesAndFindingEvidence) {
  const std::string log = (dir_ / "big.cramlog").string(), db = (dir_ / "big.db").string();
  const std::string page = (dir_ / "big.html").string();
  // clean-table seed 5 with 20 objects and frequent failures: 1,026 tasks, recovered failures (some by
  // a retry) and a fatal ObjectNotFound that fails the episode.
  auto recorded = run_cramq({"record", "--scenario", "clean-table", "--objects", "20", "--seed", "5",
                             "--grasp-failure", "0.5", "--navigation-failure", "0.2", "-o", log});
  ASSERT_EQ(recorded.exit_code, 0) << recorded.describe();
  ASSERT_EQ(run_cramq({"import", log, "-d", db}).exit_code, 0);
  auto drawn = run_cramq({"timeline", "clean-table-5", "-d", db, "--check", "--why", "-o", page});
  ASSERT_EQ(drawn.exit_code, 0) << drawn.describe();

  std::map<std::int64_t, std::int64_t> raised_by;
  const std::map<std::int64_t, Task> tasks = read_tasks(db, raised_by);
  ASSERT_GE(tasks.size(), 1000u);

  // The tasks the findings name or their proofs cite are opened too: read them off the page.
  std::ifstream in(page);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::set<std::int64_t> evidence;
  for (std::size_t at = html.find("data-tasks=\""); at != std::string::npos;
       at = html.find("data-tasks=\"", at + 1)) {
    std::istringstream ids(html.substr(at + 12, html.find('"', at + 12) - at - 12));
    for (std::int64_t id; ids >> id;) evidence.insert(id);
  }

  std::string console;
  const json r = self_test(dir_, page, console);
  ASSERT_TRUE(r.is_object());
  EXPECT_EQ(r["errors"], "") << "script errors in the page";
  EXPECT_EQ(console.find("Uncaught"), std::string::npos) << console;
  EXPECT_EQ(r["rows"], tasks.size());

  // Which rows start visible: a task's children show when its subtree holds a failed or unfinished
  // task, a failure, or a finding's evidence task.
  std::set<std::int64_t> failed_tasks;
  for (const auto& entry : raised_by) failed_tasks.insert(entry.second);
  std::map<std::int64_t, bool> open;
  std::function<bool(std::int64_t)> interesting_below = [&](std::int64_t id) {
    bool any = false;
    for (std::int64_t c : tasks.at(id).children) {
      const Task& t = tasks.at(c);
      const bool self = t.outcome == "Failed" || t.outcome.empty() || !t.ended || failed_tasks.count(c) ||
                        evidence.count(c);
      any = interesting_below(c) || self || any;
    }
    open[id] = any;
    return any;
  };
  std::set<std::int64_t> expected_visible, roots;
  std::function<void(std::int64_t)> show = [&](std::int64_t id) {
    expected_visible.insert(id);
    if (open[id])
      for (std::int64_t c : tasks.at(id).children) show(c);
  };
  for (const auto& entry : tasks) {
    if (entry.second.parent != 0) continue;
    roots.insert(entry.first);
    interesting_below(entry.first);
    show(entry.first);
  }
  EXPECT_EQ(as_set(r["visible0"]), expected_visible);
  EXPECT_LT(expected_visible.size(), tasks.size() / 2) << "most of a successful episode starts folded";

  // Unfolding a folded row shows exactly its children; folding it again restores the view.
  ASSERT_TRUE(r.contains("unfolded"));
  std::set<std::int64_t> unfolded = expected_visible;
  for (std::int64_t c : tasks.at(r["unfolded"].get<std::int64_t>()).children) unfolded.insert(c);
  EXPECT_EQ(as_set(r["visibleUnfolded"]), unfolded);
  EXPECT_EQ(r["visibleRefolded"], expected_visible.size());
  EXPECT_EQ(r["visibleAll"], tasks.size());
  EXPECT_EQ(as_set(r["visibleFoldAll"]), roots);
  EXPECT_EQ(r["visibleDefault"], expected_visible.size());

  // Two ctrl+wheel steps (1.5 each) around a bar's centre: the view is 2.25 times shorter, the bar
  // 2.25 times wider, its centre stays where it was, and the axis is relabelled.
  const json& before = r["zoomBefore"];
  const json& after = r["zoomAfter"];
  EXPECT_NEAR(before["span"].get<double>() / after["span"].get<double>(), 2.25, 1e-6);
  EXPECT_NEAR(after["width"].get<double>() / before["width"].get<double>(), 2.25, 0.05);
  EXPECT_NE(before["first"], after["first"]);
  // Panning: a 100 px drag to the left moves the view later by 100 px worth of time and the bar 100 px.
  const json& pan = r["pan"];
  EXPECT_NEAR(pan["v0After"].get<double>() - pan["v0Before"].get<double>(),
              100.0 / pan["trackWidth"].get<double>() * pan["span"].get<double>(),
              0.01 * pan["span"].get<double>());
  EXPECT_NEAR(pan["barMoved"].get<double>(), -100.0, 1.5);
  EXPECT_GT(r["fitSpan"].get<double>(), 0);

  // The axis stays on screen when the rows scroll; the page is not wider than the window.
  EXPECT_GT(r["scrolledBy"].get<double>(), 1000);
  EXPECT_NEAR(r["axisTop"].get<double>(), 0.0, 1.0);
  EXPECT_LE(r["scrollWidth"].get<int>(), r["innerWidth"].get<int>());

  // Hovering a label shows its full text (name and goal) and the task's times and outcome.
  const json& hover = r["hover"];
  EXPECT_TRUE(hover["shown"].get<bool>());
  const std::string tip = hover["tip"];
  EXPECT_EQ(tip.substr(0, tip.find('\n')), tasks.at(hover["task"].get<std::int64_t>()).label);

  // Routes: the fatal failure goes up through every ancestor to the top-level task, all Failed; a
  // failure recovered by a retry names a later attempt with the same name and goal that ended Done.
  bool saw_fatal = false, saw_retry = false;
  for (const json& route : r["routes"]) {
    const std::int64_t raiser = raised_by.at(route["failure"].get<std::int64_t>());
    EXPECT_TRUE(route["allVisible"].get<bool>()) << route.dump();
    if (route["fate"] == "fatal") {
      saw_fatal = true;
      std::set<std::int64_t> up;
      for (std::int64_t t = raiser; t != 0; t = tasks.at(t).parent) {
        up.insert(t);
        EXPECT_EQ(tasks.at(t).outcome, "Failed") << tasks.at(t).label;
      }
      EXPECT_EQ(as_set(route["rows"]), up);
      EXPECT_NE(route["detail"].get<std::string>().find("fatal"), std::string::npos);
    } else if (route["fate"] == "recovered" && !route["retry"].empty()) {
      saw_retry = true;
      // The top of the route: the task that failed with it and whose parent did not.
      const std::set<std::int64_t> on_route = as_set(route["rows"]);
      std::int64_t failed = 0;
      for (std::int64_t t : on_route) failed = on_route.count(tasks.at(t).parent) ? failed : t;
      EXPECT_TRUE(on_route.count(raiser));
      const Task& retry = tasks.at(route["retry"][0].get<std::int64_t>());
      EXPECT_EQ(retry.label, tasks.at(failed).label);
      EXPECT_EQ(retry.parent, tasks.at(failed).parent);
      EXPECT_GT(retry.id, failed);
      EXPECT_EQ(retry.outcome, "Done");
    }
  }
  EXPECT_TRUE(saw_fatal);
  EXPECT_TRUE(saw_retry);

  // Findings (with --why): clicking one highlights the tasks of its answer and of its proof, opening
  // their branches; an UnachievedGoalError names no task, so its highlighted tasks come from the proof.
  ASSERT_FALSE(r["findings"].empty());
  bool saw_unachieved = false;
  for (const json& f : r["findings"]) {
    EXPECT_TRUE(f["allVisible"].get<bool>()) << f.dump();
    std::istringstream listed(f["tasks"].get<std::string>());
    std::set<std::int64_t> ids;
    for (std::int64_t id; listed >> id;) ids.insert(id);
    EXPECT_EQ(as_set(f["evidence"]), ids) << f.dump();
    if (f["text"].get<std::string>().rfind("UnachievedGoalError", 0) == 0) {
      saw_unachieved = true;
      EXPECT_FALSE(ids.empty()) << f.dump();
    }
  }
  EXPECT_TRUE(saw_unachieved);
  // #15 item 3: every bar's anchor is its task's path (tasks.path, read here from the database), and
  // every finding about a task links to its bar: following the link with everything folded opens the
  // way down to the bar and shows it. Paths hold `#` (`transport#2`), so the links must be encoded.
  ASSERT_FALSE(r["anchors"].empty()) << r.dump().substr(0, 2000);
  for (const json& a : r["anchors"]) {
    ASSERT_TRUE(a["task"].is_number()) << a.dump();
    const Task& task = tasks.at(a["task"].get<std::int64_t>());
    EXPECT_EQ(a["target"], "task:" + task.path) << a.dump();
    EXPECT_EQ(a["text"], task.path) << a.dump();
    EXPECT_EQ(a["href"].get<std::string>().find('#', 1), std::string::npos) << a.dump();  // encoded
    EXPECT_TRUE(a["reached"].get<bool>()) << a.dump();
    EXPECT_TRUE(a["visible"].get<bool>()) << a.dump();
  }
  // A retried task deep in the tree (its path holds `#2`), reached by its anchor with all folded.
  ASSERT_TRUE(r["deepAnchor"].is_object()) << "no task path with a # in a 1,000-task episode with retries";
  const json& deep = r["deepAnchor"];
  EXPECT_GE(deep["depth"].get<int>(), 2) << deep.dump();
  EXPECT_TRUE(deep["hiddenBefore"].get<bool>()) << deep.dump();
  EXPECT_TRUE(deep["reached"].get<bool>()) << deep.dump();
  EXPECT_TRUE(deep["visible"].get<bool>()) << deep.dump();
  // The path map names the places the robot went to.
  std::set<std::string> places(r["places"].begin(), r["places"].end());
  EXPECT_TRUE(places.count("Table")) << r["places"].dump();
}

TEST_F(TimelineBrowser, TruncatedLogIsShownAsTruncatedWithItsUnfinishedTasksHatchedAndOpen) {
  const std::string page = (dir_ / "crashed.html").string(), db = (dir_ / "crashed.db").string();
  auto drawn = run_cramq({"timeline", "sample_logs/set-table-crashed.cramlog", "-o", page});
  ASSERT_EQ(drawn.exit_code, 0) << drawn.describe();
  ASSERT_EQ(run_cramq({"import", "sample_logs/set-table-crashed.cramlog", "-d", db}).exit_code, 0);
  std::map<std::int64_t, std::int64_t> raised_by;
  const std::map<std::int64_t, Task> tasks = read_tasks(db, raised_by);
  std::set<std::int64_t> unfinished;
  for (const auto& entry : tasks) {
    if (!entry.second.ended) unfinished.insert(entry.first);
  }
  ASSERT_FALSE(unfinished.empty());
  std::ifstream in(page);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("<b>Truncated log.</b>"), std::string::npos);
  std::size_t hatched = 0;
  for (auto at = html.find(" open-end\""); at != std::string::npos; at = html.find(" open-end\"", at + 1))
    ++hatched;
  EXPECT_EQ(hatched, unfinished.size());

  std::string console;
  const json r = self_test(dir_, page, console);
  ASSERT_TRUE(r.is_object());
  EXPECT_EQ(r["errors"], "");
  EXPECT_EQ(r["logEnd"], 1) << "the dashed line where the log ends";
  // Every task that never ended is on screen when the page opens (their ancestors never ended either).
  const std::set<std::int64_t> visible = as_set(r["visible0"]);
  for (std::int64_t t : unfinished) EXPECT_TRUE(visible.count(t)) << tasks.at(t).label;
}

// #16 item 6: `cramq timeline --compare A B` on the recordings of docs/reports.md's diff example (the
// same seed with and without the same-object-twice bug): every task difference `cramq diff --json`
// reports has its row, marked with its category and visible when the page opens; the page folds and
// zooms like the timeline and has no script errors.
TEST_F(TimelineBrowser, CompareAlignsTwoEpisodesAndMarksEveryDifferenceOfCramqDiff) {
  const std::string a = (dir_ / "a.cramlog").string(), b = (dir_ / "b.cramlog").string();
  const std::string page = (dir_ / "compare.html").string();
  ASSERT_EQ(run_cramq({"record", "--scenario", "set-table", "--seed", "3", "-o", a}).exit_code, 0);
  ASSERT_EQ(
      run_cramq({"record", "--scenario", "set-table", "--seed", "3", "--bug", "same-object-twice", "-o", b})
          .exit_code,
      0);
  auto drawn = run_cramq({"timeline", "--compare", a, b, "-o", page});
  ASSERT_EQ(drawn.exit_code, 0) << drawn.describe();
  auto diff = run_cramq({"diff", a, b, "--json"});
  ASSERT_EQ(diff.exit_code, 1) << diff.describe();
  const json differences = json::parse(diff.out)["pairs"][0]["differences"];

  std::ifstream in(page);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::map<std::string, std::int64_t> row_of_path;
  for (std::size_t at = html.find("<div class=\"row"); at != std::string::npos;
       at = html.find("<div class=\"row", at + 1)) {
    const std::string tag = html.substr(at, html.find('>', at) - at);
    const auto id = tag.find("data-task=\""), path = tag.find("data-path=\"");
    if (id == std::string::npos || path == std::string::npos) continue;
    row_of_path[unescape_html(tag.substr(path + 11, tag.find('"', path + 11) - path - 11))] =
        std::stoll(tag.substr(id + 11));
  }
  std::string console;
  const json r = self_test(dir_, page, console);
  ASSERT_TRUE(r.is_object());
  EXPECT_EQ(r["errors"], "");
  EXPECT_EQ(console.find("Uncaught"), std::string::npos) << console;
  const std::set<std::int64_t> visible = as_set(r["visible0"]);
  std::size_t task_differences = 0;
  for (const json& d : differences) {
    const std::string subject = d["subject"];
    if (subject.empty() || subject[0] != '/') continue;  // goals and occasions name terms, not tasks
    ++task_differences;
    ASSERT_TRUE(row_of_path.count(subject)) << subject;
    EXPECT_TRUE(visible.count(row_of_path[subject])) << subject << " is folded away";
    const std::string badge = "<span class=\"badge " + d["category"].get<std::string>() + "\">";
    // The row's own markup (up to the next row) carries the category's badge.
    const auto own = html.find("data-task=\"" + std::to_string(row_of_path[subject]) + "\"");
    const auto next = html.find("<div class=\"row", own);
    EXPECT_NE(html.substr(own, next - own).find(badge), std::string::npos) << subject;
  }
  EXPECT_GE(task_differences, 1u);
  EXPECT_NEAR(r["zoomBefore"]["span"].get<double>() / r["zoomAfter"]["span"].get<double>(), 2.25, 1e-6);
  EXPECT_LE(r["scrollWidth"].get<int>(), r["innerWidth"].get<int>());
}

// A behaviour-tree log written by BehaviorTree.CPP's own logger (data the page was not designed on):
// a crashed run, imported by the btcpp reader, renders without script errors, unfolds to every task
// and zooms.
TEST_F(TimelineBrowser, BehaviourTreeLogOfACrashedRunRendersFoldsAndZooms) {
  const fs::path source(CRAMQ_SOURCE_DIR);
  fs::path log;
  for (const fs::path& base : {source / "..", source / ".." / ".."}) {
    if (fs::exists(base / "shared/real-logs/btcpp/set-table-7-crashed.btlog"))
      log = base / "shared/real-logs/btcpp/set-table-7-crashed.btlog";
  }
  if (log.empty())
    GTEST_SKIP() << "no BehaviorTree.CPP sample files beside the source tree (shared/real-logs)";
  const std::string page = (dir_ / "bt.html").string();
  auto drawn = run_cramq({"timeline", log.string(), "-o", page});
  ASSERT_EQ(drawn.exit_code, 0) << drawn.describe();
  std::ifstream in(page);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("<b>Truncated log.</b>"), std::string::npos);
  std::size_t rows = 0;
  for (auto at = html.find("<div class=\"row\" data-task="); at != std::string::npos;
       at = html.find("<div class=\"row\" data-task=", at + 1))
    ++rows;
  std::string console;
  const json r = self_test(dir_, page, console);
  ASSERT_TRUE(r.is_object());
  EXPECT_EQ(r["errors"], "");
  EXPECT_EQ(r["rows"], rows);
  EXPECT_EQ(r["visibleAll"], rows);
  EXPECT_NEAR(r["zoomBefore"]["span"].get<double>() / r["zoomAfter"]["span"].get<double>(), 2.25, 1e-6);
  EXPECT_EQ(r["logEnd"], 1);
}

}  // namespace
}  // namespace cramq::report
