// `cramq check` in-process on a database of three fixture episodes with tests/report/check_rules.dl
// (the standard library is not loaded, so the expected findings are exactly the fixture's).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "common/cli_runner.h"
#include "exit_codes.h"
#include "fetch_episodes.h"

namespace cramq::report {
namespace {

using testing::add_fetch_episode;
using testing::FetchVariant;

std::string read(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class CheckCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("cramq-check-cli-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    db_ = path("episodes.db");
    testing::FixtureDb db(db_);
    add_fetch_episode(db, "clean", FetchVariant::kClean);
    add_fetch_episode(db, "gives-up", FetchVariant::kGraspGivesUp);
    add_fetch_episode(db, "recovers", FetchVariant::kGraspRecovers);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  int run(std::vector<std::string> args,
          const std::string& rules = std::string(CRAMQ_SOURCE_DIR) + "/tests/report/check_rules.dl") {
    out_.str("");
    err_.str("");
    // --rules takes every following file name, so it goes last.
    args.insert(args.begin(), {"cramq", "check", "--no-library"});
    args.insert(args.end(), {"--rules", rules});
    return cli::run_cli(args, out_, err_);
  }

  std::filesystem::path dir_;
  std::string db_;
  std::ostringstream out_, err_;
};

TEST_F(CheckCli, JUnitHasOneCasePerEpisodeAndRuleAndValidatesAgainstTheSchema) {
  ASSERT_EQ(run({db_, "--junit", path("junit.xml")}), cli::kExitFindings) << err_.str();
  const std::string xml = path("junit.xml");
  const cramq::testing::ProcessResult valid =
      cramq::testing::run_shell("xmllint --noout --schema " + std::string(CRAMQ_SOURCE_DIR) +
                                "/tests/report/junit.xsd " + xml + " 2>&1");
  EXPECT_EQ(valid.exit_code, 0) << valid.describe();
  EXPECT_EQ(valid.out, xml + " validates\n");
  auto x = [&](const std::string& e) {
    const cramq::testing::ProcessResult run =
        cramq::testing::run_shell("xmllint --xpath \"" + e + "\" " + xml + " 2>&1");
    EXPECT_EQ(run.exit_code, 0) << e << ": " << run.describe();
    std::string r = run.out;
    while (!r.empty() && r.back() == '\n') r.pop_back();
    return r;
  };
  EXPECT_EQ(x("count(//testcase)"), "6");  // 3 episodes x 2 error rules (Grasped is not one)
  EXPECT_EQ(x("count(//testcase[@name='Grasped'])"), "0");
  EXPECT_EQ(x("count(//testsuite[@name='clean']/testcase[@name='FailedTaskError']/failure)"), "0");
  EXPECT_EQ(x("count(//testsuite[@name='gives-up']/testcase[@name='FailedTaskError']/failure)"), "1");
  const std::string text =
      x("string(//testsuite[@name='recovers']/testcase[@name='FailedTaskError']/failure)");
  EXPECT_NE(text.find("FailedTaskError(Task#"), std::string::npos) << text;
  EXPECT_NE(text.find(", 7.500s) at 7.500s"), std::string::npos) << text;
}

TEST_F(CheckCli, JsonListsExactlyTheFindings) {
  ASSERT_EQ(run({db_, "--json", path("check.json")}), cli::kExitFindings) << err_.str();
  const auto j = nlohmann::json::parse(read(path("check.json")));
  EXPECT_EQ(j["episodes"], 3);
  EXPECT_EQ(j["rules"], (nlohmann::json{"FailedTaskError", "UnachievedGoalError"}));
  std::map<std::string, int> failed;
  for (const auto& f : j["findings"]) {
    if (f["rule"] == "FailedTaskError") {
      ++failed[f["episode"]];
      EXPECT_TRUE(f["t_ns"].is_number());
    }
  }
  // gives-up: three attempts and Main; recovers: the first attempt.
  EXPECT_EQ(failed, (std::map<std::string, int>{{"gives-up", 4}, {"recovers", 1}}));
  EXPECT_EQ(j["new_findings"], j["findings"].size());
  EXPECT_TRUE(j["timing"]["rule_seconds"].contains("FailedTaskError"));
}

TEST_F(CheckCli, MarkdownSummarisesPerRule) {
  ASSERT_EQ(run({db_, "--markdown", path("summary.md")}), cli::kExitFindings) << err_.str();
  const std::string md = read(path("summary.md"));
  EXPECT_NE(md.find("| :x: `FailedTaskError` | 2 | 5 | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("- **gives-up**: `FailedTaskError(Task#"), std::string::npos) << md;
}

// #19 item 3: with --why every finding carries its proof in JUnit, JSON and Markdown.
TEST_F(CheckCli, WhyPutsEachFindingsExplanationInEveryReport) {
  ASSERT_EQ(run({db_, "--why", "--junit", path("junit.xml"), "--json", path("check.json"), "--markdown",
                 path("summary.md")}),
            cli::kExitFindings)
      << err_.str();
  const cramq::testing::ProcessResult valid =
      cramq::testing::run_shell("xmllint --noout --schema " + std::string(CRAMQ_SOURCE_DIR) +
                                "/tests/report/junit.xsd " + path("junit.xml"));
  EXPECT_EQ(valid.exit_code, 0) << valid.describe();
  const std::string xml = read(path("junit.xml"));
  EXPECT_NE(xml.find("why FailedTaskError(Task#"), std::string::npos) << xml;
  EXPECT_NE(xml.find("by report/check_rules.dl:3"), std::string::npos) << xml;
  EXPECT_NE(xml.find("TaskOutcome("), std::string::npos) << xml;
  const auto j = nlohmann::json::parse(read(path("check.json")));
  ASSERT_FALSE(j["findings"].empty());
  for (const auto& f : j["findings"]) {
    ASSERT_TRUE(f.contains("why")) << f.dump();
    EXPECT_NE(f["why"].get<std::string>().find(" stored"), std::string::npos) << f.dump();
  }
  const std::string md = read(path("summary.md"));
  EXPECT_NE(md.find("<details><summary>why</summary>"), std::string::npos) << md;
  // Without --why the reports stay as they were.
  ASSERT_EQ(run({db_, "--json", path("plain.json")}), cli::kExitFindings) << err_.str();
  EXPECT_FALSE(nlohmann::json::parse(read(path("plain.json")))["findings"][0].contains("why"));
}

TEST_F(CheckCli, NoFindingsExitsZero) {
  std::ofstream(path("quiet.dl")) << "NeverError(t) :- Task(t), TaskOutcome(t, Evaporated).\n";
  EXPECT_EQ(run({db_}, path("quiet.dl")), cli::kExitOk) << err_.str();
  EXPECT_NE(out_.str().find("3 episodes, 1 error rules: 0 new findings"), std::string::npos) << out_.str();
}

TEST_F(CheckCli, BaselineSuppressesAcceptedFindingsOnly) {
  ASSERT_EQ(run({db_, "--write-baseline", path("baseline.txt")}), cli::kExitOk) << err_.str();
  EXPECT_EQ(run({db_, "--baseline", path("baseline.txt"), "--json", path("b.json")}), cli::kExitOk)
      << out_.str();
  // Drop the accepted FailedTaskError of `recovers`: that finding is new again, the rest stays accepted.
  std::string kept;
  std::istringstream lines(read(path("baseline.txt")));
  std::size_t total = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.starts_with("recovers\tFailedTaskError(")) continue;
    if (!line.starts_with("#")) ++total;
    kept += line + "\n";
  }
  std::ofstream(path("baseline.txt")) << kept;
  EXPECT_EQ(run({db_, "--baseline", path("baseline.txt"), "--json", path("b.json")}), cli::kExitFindings);
  const auto j = nlohmann::json::parse(read(path("b.json")));
  EXPECT_EQ(j["new_findings"], 1);
  EXPECT_EQ(j["accepted_findings"], total);
}

TEST_F(CheckCli, MalformedBaselineIsBadInputWithItsLine) {
  std::ofstream(path("bad.txt")) << "# header\nno tab here\n";
  EXPECT_EQ(run({db_, "--baseline", path("bad.txt")}), cli::kExitBadInput);
  EXPECT_NE(err_.str().find("bad.txt:2:"), std::string::npos) << err_.str();
}

TEST_F(CheckCli, RuleFileWithAnErrorIsBadInput) {
  std::ofstream(path("broken.dl")) << "BrokenError(x) :- Task(x\n";
  EXPECT_EQ(run({db_}, path("broken.dl")), cli::kExitBadInput);
  EXPECT_NE(err_.str().find("broken.dl:"), std::string::npos) << err_.str();
}

TEST_F(CheckCli, MissingInputIsBadInput) {
  EXPECT_EQ(run({path("nope.db")}), cli::kExitBadInput);
  EXPECT_NE(err_.str().find("nope.db"), std::string::npos) << err_.str();
}

TEST_F(CheckCli, HtmlWritesAPagePerEpisodeAndAnIndex) {
  ASSERT_EQ(run({db_, "--html", path("html")}), cli::kExitFindings) << err_.str();
  std::size_t pages = 0;
  for (const auto& entry : std::filesystem::directory_iterator(path("html")))
    pages += entry.path().extension() == ".html";
  EXPECT_EQ(pages, 4u);
  EXPECT_NE(read(path("html/index.html")).find("gives-up"), std::string::npos);
}

}  // namespace
}  // namespace cramq::report

namespace cramq::report {
namespace {

TEST_F(CheckCli, TimelineHtmlWithCheckShowsTheEpisodesResults) {
  out_.str("");
  err_.str("");
  const std::string page = path("t.html");
  ASSERT_EQ(cli::run_cli({"cramq", "timeline", "gives-up", "-d", db_, "-o", page, "--check", "--no-library",
                          "--rules", std::string(CRAMQ_SOURCE_DIR) + "/tests/report/check_rules.dl"},
                         out_, err_),
            cli::kExitOk)
      << err_.str();
  const std::string html = read(page);
  EXPECT_NE(html.find("<td>FailedTaskError</td><td class=\"fail\">fail</td>"), std::string::npos);
  EXPECT_NE(html.find("FailedTaskError(Task#"), std::string::npos);
  EXPECT_EQ(html.find("recovers"), std::string::npos);  // only this episode's results
}

}  // namespace
}  // namespace cramq::report
