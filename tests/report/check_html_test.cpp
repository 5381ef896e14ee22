// write_check_html (`cramq check --html DIR`): a page per episode with its results, and an index.
#include "cramq/report/check_html.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "cramq/report/episode.h"
#include "fetch_episodes.h"

namespace cramq::report {
namespace {

using testing::add_fetch_episode;
using testing::FetchVariant;
using testing::FixtureDb;
using cramq::testing::operator""_s;

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

class CheckHtml : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("cramq-check-html-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(CheckHtml, PageNameKeepsOnlySafeCharactersAndTheUuidPrefix) {
  EXPECT_EQ(check_page_name("set-table-1_x", "0123456789abcdef"), "set-table-1_x-01234567.html");
  EXPECT_EQ(check_page_name("a/b <c>", "0123456789abcdef"), "a_b__c_-01234567.html");
  EXPECT_EQ(check_page_name("", "0123456789abcdef"), "episode-01234567.html");
}

TEST_F(CheckHtml, IndexLinksEveryEpisodePageWithItsNewAndAcceptedFindings) {
  FixtureDb db((dir_ / "episodes.db").string());
  add_fetch_episode(db, "gives<up>&", FetchVariant::kGraspGivesUp);
  add_fetch_episode(db, "clean", FetchVariant::kClean);
  auto episodes = list_episodes(db.database());
  ASSERT_TRUE(episodes) << episodes.status().to_string();
  ASSERT_EQ(episodes->size(), 2u);
  const EpisodeSummary& bad = (*episodes)[0].name == "clean" ? (*episodes)[1] : (*episodes)[0];
  const EpisodeSummary& good = (*episodes)[0].name == "clean" ? (*episodes)[0] : (*episodes)[1];

  CheckReport report;
  report.rules = {"FailedTaskError", "UnachievedGoalError"};
  report.episodes = 2;
  CheckCase failed{bad.name, bad.uuid, "episodes.db", "FailedTaskError", {}, 0.0, ""};
  failed.findings.push_back({"FailedTaskError(Task#3)", 5_s, false, "", {3}, {}, {}});
  CheckCase unachieved{bad.name, bad.uuid, "episodes.db", "UnachievedGoalError", {}, 0.0, ""};
  unachieved.findings.push_back(
      {"UnachievedGoalError(ObjectPlacedAt(Cup1, Counter))", -1, true, "", {}, {}, {}});
  report.cases = {failed, unachieved, {good.name, good.uuid, "episodes.db", "FailedTaskError", {}, 0.0, ""}};

  const std::filesystem::path out = dir_ / "html" / "nested";  // created with its parent
  ASSERT_TRUE(write_check_html(out.string(), {&db.database()}, report).is_ok());

  std::size_t pages = 0;
  for (const auto& entry : std::filesystem::directory_iterator(out))
    pages += entry.path().extension() == ".html";
  EXPECT_EQ(pages, 3u);  // two episodes and the index
  const std::string index = read(out / "index.html");
  EXPECT_EQ(occurrences(index, "<tr><td><a href="), 2u) << index;
  const std::string bad_page = check_page_name(bad.name, bad.uuid);
  EXPECT_NE(index.find("<a href=\"" + bad_page +
                       "\">gives&lt;up&gt;&amp;</a></td><td class=\"fail\">1</td><td>1</td>"),
            std::string::npos)
      << index;
  EXPECT_EQ(index.find("gives<up>"), std::string::npos);  // the name is escaped
  EXPECT_NE(index.find("<a href=\"" + check_page_name(good.name, good.uuid) +
                       "\">clean</a></td><td>0</td><td>0</td>"),
            std::string::npos)
      << index;

  // The episode's page shows its own results, the accepted one marked, times where the answer has one.
  const std::string page = read(out / bad_page);
  EXPECT_NE(page.find("FailedTaskError(Task#3) at 5.000s"), std::string::npos);
  EXPECT_NE(page.find("(accepted) UnachievedGoalError(ObjectPlacedAt(Cup1, Counter))"), std::string::npos);
  EXPECT_EQ(read(out / check_page_name(good.name, good.uuid)).find("Task#3"), std::string::npos);
}

TEST_F(CheckHtml, DirectoryThatCannotBeCreatedIsAnIoErrorNamingIt) {
  FixtureDb db((dir_ / "episodes.db").string());
  add_fetch_episode(db, "clean", FetchVariant::kClean);
  std::ofstream(dir_ / "a-file") << "x";
  const std::string out = (dir_ / "a-file" / "html").string();
  const Status s = write_check_html(out, {&db.database()}, CheckReport{});
  EXPECT_EQ(s.code(), StatusCode::kIOError) << s.to_string();
  EXPECT_NE(s.message().find(out), std::string::npos) << s.message();
}

}  // namespace
}  // namespace cramq::report
