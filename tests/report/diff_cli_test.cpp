// `cramq diff` through the CLI, in-process, on database files built by the fixtures.
#include <algorithm>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "cramq/core/readable.h"
#include "diff_command.h"
#include "exit_codes.h"
#include "fetch_episodes.h"

namespace cramq::report {
namespace {

using testing::add_fetch_episode;
using testing::FetchVariant;
using testing::FixtureDb;

std::ptrdiff_t line_count(const std::string& s) {
  return std::count(s.begin(), s.end(), '\n');
}

class DiffCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("cramq-diff-cli-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    a_ = (dir_ / "a.db").string();
    b_ = (dir_ / "b.db").string();
    FixtureDb a(a_), b(b_);
    add_fetch_episode(a, "seed1", FetchVariant::kClean);
    add_fetch_episode(a, "seed2", FetchVariant::kClean);
    add_fetch_episode(b, "seed1", FetchVariant::kGraspRecovers);
    add_fetch_episode(b, "seed2", FetchVariant::kClean);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  int run(std::vector<std::string> args) {
    out_.str("");
    err_.str("");
    args.insert(args.begin(), {"cramq", "diff"});
    return cli::run_cli(args, out_, err_);
  }

  std::filesystem::path dir_;
  std::string a_, b_;
  std::ostringstream out_, err_;
};

TEST_F(DiffCli, TwoDatabasesAreComparedPairByPairAsJson) {
  EXPECT_EQ(run({a_, b_, "--json"}), cli::kExitFindings) << err_.str();
  const auto j = nlohmann::json::parse(out_.str());
  ASSERT_EQ(j["pairs"].size(), 2u);
  EXPECT_EQ(j["counts"]["failures"], 1);
  EXPECT_EQ(j["counts"]["retries"], 1);
  EXPECT_EQ(j["counts"]["episodes"], 0);
}

TEST_F(DiffCli, EpisodesByNameInTwoDatabases) {
  EXPECT_EQ(run({"seed2", "seed2", "-d", a_, "--db-b", b_}), cli::kExitOk) << err_.str();
  EXPECT_NE(out_.str().find("no differences"), std::string::npos) << out_.str();
  EXPECT_EQ(run({"seed1", "seed1", "-d", a_, "--db-b", b_}), cli::kExitFindings) << err_.str();
  EXPECT_NE(out_.str().find("retries"), std::string::npos) << out_.str();
}

TEST_F(DiffCli, FailOnLimitsWhichCategoriesFailTheRun) {
  EXPECT_EQ(run({a_, b_, "--fail-on", "outcome,added"}), cli::kExitOk) << err_.str();
  EXPECT_EQ(run({a_, b_, "--fail-on", "failures"}), cli::kExitFindings) << err_.str();
  EXPECT_EQ(run({a_, b_, "--fail-on", "none"}), cli::kExitOk) << err_.str();
}

TEST_F(DiffCli, UnknownFailOnCategoryIsBadInput) {
  EXPECT_EQ(run({a_, b_, "--fail-on", "outcomes"}), cli::kExitBadInput);
  EXPECT_NE(err_.str().find("'outcomes'"), std::string::npos) << err_.str();
  EXPECT_EQ(line_count(err_.str()), 1);
}

TEST_F(DiffCli, UnknownEpisodeIsBadInputInOneLine) {
  EXPECT_EQ(run({"seed1", "nope", "-d", a_}), cli::kExitBadInput);
  EXPECT_NE(err_.str().find("no episode 'nope'"), std::string::npos) << err_.str();
  EXPECT_EQ(line_count(err_.str()), 1);
}

TEST_F(DiffCli, ADatabaseWithManyEpisodesAgainstOneEpisodeNeedsAName) {
  EXPECT_EQ(run({a_, "seed1", "-d", b_}), cli::kExitBadInput);
  EXPECT_NE(err_.str().find("holds 2 episodes"), std::string::npos) << err_.str();
}

TEST_F(DiffCli, BadDurationThresholdIsBadInput) {
  EXPECT_EQ(run({a_, b_, "--duration-threshold", "50"}), cli::kExitBadInput);
  EXPECT_NE(err_.str().find("needs a unit"), std::string::npos) << err_.str();
  EXPECT_EQ(run({a_, b_, "--duration-threshold", "10%,100ms", "--fail-on", "duration"}), cli::kExitOk)
      << err_.str();
}

// On a terminal the text's lines are cut to its width (as query's tables), never with --wide, in a
// file or a pipe (columns 0: what run_cli's setup gives when standard output is no terminal).
TEST_F(DiffCli, TextLinesAreCutToTheTerminalUnlessWide) {
  cli::DiffOptions options;
  options.a = a_;
  options.b = b_;
  std::ostringstream full, cut, wide, err;
  EXPECT_EQ(cli::run_diff(options, full, err), cli::kExitFindings) << err.str();
  options.columns = 30;
  EXPECT_EQ(cli::run_diff(options, cut, err), cli::kExitFindings) << err.str();
  options.wide = true;
  EXPECT_EQ(cli::run_diff(options, wide, err), cli::kExitFindings) << err.str();
  EXPECT_EQ(wide.str(), full.str());
  EXPECT_EQ(full.str().find("\u2026"), std::string::npos);
  std::istringstream full_lines(full.str()), cut_lines(cut.str());
  bool any_cut = false;
  for (std::string f, c; std::getline(full_lines, f) && std::getline(cut_lines, c);) {
    EXPECT_LE(display_columns(c), 30u) << c;
    if (display_columns(f) <= 30) {
      EXPECT_EQ(c, f);
    } else {
      any_cut = true;
      EXPECT_EQ(c.substr(0, c.size() - std::string("\u2026").size()), f.substr(0, c.size() - 3)) << c;
    }
  }
  EXPECT_TRUE(any_cut) << full.str();
  EXPECT_EQ(line_count(cut.str()), line_count(full.str()));
}

}  // namespace
}  // namespace cramq::report
