// #16 item 6: `cramq stats` over the sample logs, checked against the database the same logs import
// into: each task name's count and quartiles, and the failures per class and episode.
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "common/cli_runner.h"

namespace cramq::report {
namespace {

namespace fs = std::filesystem;
using cramq::testing::run_cramq;

class StatsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cramq-stats-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string read(const fs::path& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  fs::path dir_;
};

// q(p) = d[p (n - 1)], interpolated linearly between neighbours.
std::int64_t quantile(const std::vector<std::int64_t>& d, double p) {
  const double at = p * static_cast<double>(d.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(at));
  const auto hi = static_cast<std::size_t>(std::ceil(at));
  return d[lo] +
         static_cast<std::int64_t>((at - static_cast<double>(lo)) * static_cast<double>(d[hi] - d[lo]));
}

TEST_F(StatsCli, DurationsAndFailuresMatchTheImportedTables) {
  const std::string json_path = (dir_ / "stats.json").string(), db = (dir_ / "s.db").string();
  auto run = run_cramq({"stats", "sample_logs", "-o", json_path});
  ASSERT_EQ(run.exit_code, 0) << run.describe();
  ASSERT_EQ(run_cramq({"import", "sample_logs", "-d", db}).exit_code, 0);

  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  std::map<std::string, std::vector<std::int64_t>> durations;
  std::map<std::string, int> never_ended;
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(h,
                     "SELECT COALESCE(n.functor, n.text), k.t_end - k.t_start, k.t_end IS NULL FROM tasks k "
                     "JOIN terms n ON n.term = k.name",
                     -1, &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW) {
    const std::string name = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    if (sqlite3_column_int(s, 2)) {
      never_ended[name] += 1;
    } else {
      durations[name].push_back(sqlite3_column_int64(s, 1));
    }
  }
  sqlite3_finalize(s);
  std::map<std::pair<std::string, std::string>, int> failures;  // (episode uuid, class) -> count
  sqlite3_prepare_v2(h,
                     "SELECT e.uuid, c.text, count(*) FROM failures f JOIN terms c ON c.term = f.class JOIN "
                     "episodes e ON e.episode = f.episode GROUP BY 1, 2",
                     -1, &s, nullptr);
  while (sqlite3_step(s) == SQLITE_ROW) {
    failures[{reinterpret_cast<const char*>(sqlite3_column_text(s, 0)),
              reinterpret_cast<const char*>(sqlite3_column_text(s, 1))}] = sqlite3_column_int(s, 2);
  }
  sqlite3_finalize(s);
  sqlite3_close(h);

  const nlohmann::json j = nlohmann::json::parse(read(json_path));
  ASSERT_EQ(j["durations"].size(), std::max(durations.size(), never_ended.size()));
  for (const auto& d : j["durations"]) {
    const std::string name = d["name"];
    std::vector<std::int64_t> v = durations[name];
    std::sort(v.begin(), v.end());
    EXPECT_EQ(d["count"], v.size()) << name;
    EXPECT_EQ(d["never_ended"], never_ended[name]) << name;
    if (v.empty()) continue;
    EXPECT_EQ(d["min_ns"], v.front()) << name;
    EXPECT_EQ(d["max_ns"], v.back()) << name;
    EXPECT_EQ(d["median_ns"], quantile(v, 0.5)) << name;
    EXPECT_EQ(d["q1_ns"], quantile(v, 0.25)) << name;
    EXPECT_EQ(d["q3_ns"], quantile(v, 0.75)) << name;
  }
  ASSERT_EQ(j["episodes"].size(), 5u);
  std::size_t cells = 0;
  for (const auto& e : j["episodes"]) {
    for (const auto& [cls, n] : e["failures"].items()) {
      const std::pair<std::string, std::string> key(e["uuid"].get<std::string>(), cls);
      EXPECT_EQ(n, failures[key]) << e["name"] << " " << cls;
      ++cells;
    }
  }
  EXPECT_EQ(cells, failures.size());

  // The page: one box per task name that ended, one table row per episode.
  const std::string html_path = (dir_ / "durations.html").string();
  ASSERT_EQ(run_cramq({"stats", "sample_logs", "-o", html_path}).exit_code, 0);
  const std::string html = read(html_path);
  std::size_t boxes = 0, rows = 0;
  for (auto at = html.find("<g class=\"box\""); at != std::string::npos;
       at = html.find("<g class=\"box\"", at + 1))
    ++boxes;
  for (auto at = html.find("<tr class=\"episode\""); at != std::string::npos;
       at = html.find("<tr class=\"episode\"", at + 1))
    ++rows;
  EXPECT_EQ(boxes, durations.size());
  EXPECT_EQ(rows, 5u);
  EXPECT_NE(html.find("data-name=\"navigate\" data-median=\"" + std::to_string([&] {
                        std::vector<std::int64_t> v = durations["navigate"];
                        std::sort(v.begin(), v.end());
                        return quantile(v, 0.5);
                      }()) +
                      "\""),
            std::string::npos);
}

TEST_F(StatsCli, AnUnknownOutputKindAndAMissingInputAreBadInput) {
  auto png = run_cramq({"stats", "sample_logs", "-o", (dir_ / "x.png").string()});
  EXPECT_EQ(png.exit_code, 2);
  EXPECT_NE(png.err.find("give a .html or .json file"), std::string::npos) << png.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
  auto missing = run_cramq({"stats", (dir_ / "nope.db").string()});
  EXPECT_EQ(missing.exit_code, 2) << missing.describe();
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1) << missing.err;
}

TEST_F(StatsCli, WithoutOutputATableGoesToStandardOutput) {
  auto run = run_cramq({"stats", "sample_logs/clean-table.cramlog"});
  ASSERT_EQ(run.exit_code, 0) << run.describe();
  EXPECT_NE(run.out.find("median"), std::string::npos);
  EXPECT_NE(run.out.find("ObjectNotFound: 4 in 1 of 1 episodes"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace cramq::report
