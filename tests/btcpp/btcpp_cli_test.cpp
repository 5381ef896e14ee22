// #17 through the real CLI: import, query, check, diff and timeline on BehaviorTree.CPP's files.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "btcpp_util.h"
#include "common/cli_runner.h"
#include "common/temp_dir.h"

namespace cramq::btcpp {
namespace {

using cramq::testing::TempDir;
using testing::real_logs;

using CliRun = cramq::testing::ProcessResult;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

CliRun cramq(const TempDir& /*dir*/, const std::string& args) {
  return cramq::testing::run_cramq_shell(args);
}

std::string q(const std::filesystem::path& p) {
  return "'" + p.string() + "'";
}
std::string map_file() {
  return std::string(CRAMQ_SOURCE_DIR) + "/share/btcpp/set-table-map.json";
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// #17 item 1: import of a directory of both formats, idempotent, truncation reported.
TEST(BtcppCli, ImportsADirectoryOfBothFormatsOnceAndSaysWhatIsTruncated) {
  CRAMQ_REQUIRE_BT_LOGS();
  TempDir dir;
  const std::string db = dir.file("bt.db");
  CliRun run = cramq(dir, "import -v " + q(real_logs()) + " -d " + q(db) + " --map " + q(map_file()));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("14 imported, 0 already present, 0 failed"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("set-table-7-crashed.btlog: episode"), std::string::npos) << run.out;
  EXPECT_NE(run.err.find("set-table-7-crashed.btlog: truncated: imported the"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("tasks left open: the file ends before they did"), std::string::npos) << run.err;
  CliRun again = cramq(dir, "import " + q(real_logs()) + " -d " + q(db) + " --map " + q(map_file()));
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("0 imported, 14 already present (--replace imports them again), 0 failed"),
            std::string::npos)
      << again.out;
}

// #17 item 3: a bad mapping file stops the import with a located error (exit 2), nothing imported.
TEST(BtcppCli, BadMappingIsALocatedErrorAndImportsNothing) {
  CRAMQ_REQUIRE_BT_LOGS();
  TempDir dir;
  const std::string map = dir.file("map.json");
  std::ofstream(map) << "{\n  \"nodes\": {\n    \"Place\": {\"goal\": \"Achieve(\"}\n  }\n}\n";
  CliRun run = cramq(dir, "import " + q(real_logs() / "set-table-1.btlog") + " -d " + q(dir.file("x.db")) +
                              " --map " + q(map));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(map + ":3:"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.db")));
}

// #17 item 1: query straight on a file; the default (no map) has tasks, statuses and failures.
TEST(BtcppCli, QueryOnAFileWithoutAMapAnswersTasksAndFailures) {
  CRAMQ_REQUIRE_BT_LOGS();
  TempDir dir;
  CliRun run =
      cramq(dir, "query " + q(real_logs() / "set-table-3.btdb") +
                     " --format csv -e 'TaskFailureDescription(t, e), FailureClass(e, c), TaskName(t, n).'");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("ObjectNotFound"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("NavigationFailed"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("ManipulationFailed"), std::string::npos) << run.out;
  CliRun goals =
      cramq(dir, "query " + q(real_logs() / "set-table-3.btdb") + " --format csv -e 'TaskGoal(t, g).'");
  EXPECT_EQ(goals.exit_code, 0) << goals.err;
  EXPECT_EQ(occurrences(goals.out, "\n"), 1u) << goals.out;  // the header only: no map, no goals
}

}  // namespace
}  // namespace cramq::btcpp

namespace cramq::btcpp {
namespace {

// #17 item 4: diff of a clean and a bug run shows the second transport's object change (.btdb: ports).
TEST(BtcppCli, DiffOfACleanAndABugRunShowsTheSecondTransportsObject) {
  CRAMQ_REQUIRE_BT_LOGS();
  TempDir dir;
  const std::string db = dir.file("bt.db");
  CliRun import = cramq(dir, "import " + q(real_logs() / "set-table-1.btdb") + " " +
                                 q(real_logs() / "set-table-4-same-object-twice.btdb") + " -d " + q(db) +
                                 " --map " + q(map_file()));
  ASSERT_EQ(import.exit_code, 0) << import.err;
  CliRun run = cramq(dir, "diff set-table-1.btdb set-table-4-same-object-twice.btdb -d " + q(db));
  EXPECT_NE(run.out.find("only in B: Done"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("added     /Sequence/Transport[Achieve(ObjectPlacedAt(Cup1, Sideboard))]"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("missing   /Sequence/Transport[Achieve(ObjectPlacedAt(Mug1, Sideboard))]"),
            std::string::npos)
      << run.out;
}

// #17 item 4: the timeline draws a behaviour-tree run, straight from the file.
TEST(BtcppCli, TimelineDrawsARun) {
  CRAMQ_REQUIRE_BT_LOGS();
  TempDir dir;
  const std::string html = dir.file("t.html");
  CliRun run = cramq(dir, "timeline " + q(real_logs() / "set-table-3.btlog") + " -o " + q(html));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("(147 tasks, 8 failures)"), std::string::npos) << run.out;
  const std::string page = slurp(html);
  EXPECT_NE(page.find("<div class=\"row\" data-task="), std::string::npos);  // the timeline page's task rows
  EXPECT_NE(page.find("NavigateTo"), std::string::npos);
}

}  // namespace
}  // namespace cramq::btcpp
