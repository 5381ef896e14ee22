// The HTML page of `cramq timeline` opened in headless Chromium: it renders (the page's own script
// writes the SVG's size into #render-check, read back with --dump-dom), has no script errors, and a
// screenshot is taken. Skipped only when chromium is not installed (CI installs it).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "common/cli_runner.h"
#include "cramq/report/timeline.h"
#include "fetch_episodes.h"

namespace cramq::report {
namespace {

std::string find_chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"}) {
    if (std::filesystem::exists(p)) return p;
  }
  return "";
}

TEST(TimelineBrowser, HtmlPageRendersInHeadlessChromiumWithoutErrors) {
  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium is not installed";

  testing::FixtureDb db;
  const auto e = testing::add_fetch_episode(db, "fetch", testing::FetchVariant::kGraspRecovers);
  for (int i = 0; i < 300; ++i) db.pose(e, "Robot", i * 70 * kNanosPerMilli, 0.01 * i, 0.004 * i);
  LoadOptions load;
  load.robot_path = true;
  EpisodeData data = *load_episode(db.handle(), e, load);

  const auto dir = std::filesystem::temp_directory_path() / ("cramq-browser-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string page = (dir / "timeline.html").string();
  std::ofstream(page) << render_timeline_html(
      data, {{"UnachievedGoalError", {}}, {"FailedGraspError", {"FailedGraspError(Task#3) at 7.400s"}}});
  const std::string flags =
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking"
      " --disable-component-update --disable-sync --window-size=1400,900";
  const std::string dom =
      cramq::testing::run_shell(chromium + flags + " --user-data-dir=" + (dir / "profile-dom").string() +
                                " --enable-logging=stderr --v=0 --dump-dom file://" + page + " 2>" +
                                (dir / "stderr.txt").string())
          .out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex(R"(id="render-check">svg (\d+)x(\d+) tasks (\d+)<)")))
      << dom.substr(0, 2000);
  EXPECT_GT(std::stoi(m[1]), 0);
  EXPECT_GT(std::stoi(m[2]), 0);
  EXPECT_EQ(m[3], std::to_string(data.tasks.size()));
  EXPECT_NE(dom.find("<pre id=\"js-errors\"></pre>"), std::string::npos) << "script errors in the page";
  std::ifstream log(dir / "stderr.txt");
  const std::string console((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_EQ(console.find("Uncaught"), std::string::npos) << console;

  const std::string png = (dir / "shot.png").string();
  cramq::testing::run_shell(chromium + flags + " --user-data-dir=" + (dir / "profile-shot").string() +
                            " --screenshot=" + png + " file://" + page + " 2>/dev/null");
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 10000u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cramq::report
