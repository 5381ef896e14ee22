// `cramq check` on episodes that `cramq record` wrote and `cramq import` imported, through the real CLI:
// findings name tasks by their paths, so baseline keys do not move when other episodes are added,
// removed or re-imported (#15 item 3), and a truncated log is a JUnit <error> that says where the log
// broke and what was salvaged, in every report format, and each test case's time is its own (#15
// item 4).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/cli_runner.h"

namespace cramq::testing {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The baseline's lines of the episodes named `names` (its comment lines dropped).
std::set<std::string> lines_of(const std::string& baseline, const std::set<std::string>& names) {
  std::set<std::string> out;
  std::istringstream in(baseline);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (names.count(line.substr(0, line.find('\t')))) out.insert(line);
  }
  return out;
}

// The value of attribute `name` in the XML element that starts `line`, or "".
std::string attribute(const std::string& line, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t begin = line.find(key);
  if (begin == std::string::npos) return "";
  const std::size_t end = line.find('"', begin + key.size());
  return line.substr(begin + key.size(), end - begin - key.size());
}

class CheckIdentity : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cramq-check-identity-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // One set-table episode with frequent grasp failures, so that FailedTaskError has tasks to name.
  std::string record(const std::string& name, int seed, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {
        "record", "--scenario",  "set-table", "--seed", std::to_string(seed),   "--grasp-failure",
        "0.5",    "--pose-rate", "5",         "-o",     path(name + ".cramlog")};
    args.insert(args.end(), extra.begin(), extra.end());
    ProcessResult r = run_cramq(args);
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    return path(name + ".cramlog");
  }

  void import(const std::string& db, const std::vector<std::string>& logs, bool replace = false) {
    std::vector<std::string> args = {"import", "-d", db};
    if (replace) args.push_back("--replace");
    args.insert(args.end(), logs.begin(), logs.end());
    ProcessResult r = run_cramq(args);
    ASSERT_EQ(r.exit_code, 0) << r.describe();
  }

  ProcessResult check(const std::string& db, const std::vector<std::string>& extra) {
    std::vector<std::string> args = {"check", db, "--no-library"};
    args.insert(args.end(), extra.begin(), extra.end());
    args.insert(args.end(), {"--rules", std::string(CRAMQ_SOURCE_DIR) + "/tests/report/check_rules.dl"});
    return run_cramq(args);
  }

  std::string baseline(const std::string& db) {
    const std::string out = path("baseline-" + fs::path(db).stem().string() + ".txt");
    ProcessResult r = check(db, {"--write-baseline", out});
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    return read(out);
  }

  fs::path dir_;
};

TEST_F(CheckIdentity, BaselineKeysNameTasksByPathAndDoNotDependOnOtherEpisodes) {
  std::vector<std::string> logs;
  for (int seed = 1; seed <= 4; ++seed) logs.push_back(record("ep" + std::to_string(seed), seed));
  // One database with episodes 1 and 2; another with all four in another order, so every task of
  // episodes 1 and 2 has other row ids there.
  import(path("two.db"), {logs[0], logs[1]});
  import(path("four.db"), {logs[3], logs[2], logs[1], logs[0]});
  const std::set<std::string> names = {"set-table-1", "set-table-2"};  // `cramq record` names them by seed
  const std::set<std::string> two = lines_of(baseline(path("two.db")), names);
  const std::set<std::string> four = lines_of(baseline(path("four.db")), names);
  ASSERT_FALSE(two.empty()) << "no FailedTaskError findings: the grasp failures did not happen";
  EXPECT_EQ(two, four);
  for (const std::string& line : two) {
    EXPECT_EQ(line.find("Task#"), std::string::npos) << line;
    EXPECT_NE(line.find("FailedTaskError(set-table/"), std::string::npos) << line;
  }
  // Re-importing an episode (new row ids again) and removing others keeps the keys.
  import(path("two.db"), {logs[0]}, /*replace=*/true);
  EXPECT_EQ(lines_of(baseline(path("two.db")), names), two);
  // The baseline of one database accepts the same episodes' findings in the other.
  ProcessResult r = check(path("four.db"), {"--baseline", path("baseline-two.txt")});
  EXPECT_NE(r.out.find("new findings"), std::string::npos) << r.describe();
  ProcessResult json =
      check(path("four.db"), {"--baseline", path("baseline-two.txt"), "--json", path("four.json")});
  const nlohmann::json report = nlohmann::json::parse(read(path("four.json")));
  for (const auto& f : report["findings"]) {
    const std::string episode = f["episode"].get<std::string>();
    EXPECT_EQ(f["accepted"].get<bool>(), names.count(episode) > 0) << f.dump();
  }
}

TEST_F(CheckIdentity, QueryPrintsTaskPathsAndIdsOnlyWithIds) {
  const std::string log = record("ep1", 1);
  import(path("one.db"), {log});
  ProcessResult paths = run_cramq(
      {"query", path("one.db"), "--format", "csv", "-e", "?- TaskName(t, 'set-table'), TopLevel(t)."});
  ASSERT_EQ(paths.exit_code, 0) << paths.describe();
  EXPECT_NE(paths.out.find(",set-table\n"), std::string::npos) << paths.out;
  ProcessResult ids = run_cramq({"query", path("one.db"), "--format", "csv", "--ids", "-e",
                                 "?- TaskName(t, 'set-table'), TopLevel(t)."});
  ASSERT_EQ(ids.exit_code, 0) << ids.describe();
  EXPECT_NE(ids.out.find(",Task#"), std::string::npos) << ids.out;
  // TaskPath gives the path as a string, and a path selects its task.
  ProcessResult child = run_cramq({"query", path("one.db"), "--format", "csv", "-e",
                                   "?- TaskPath(t, \"set-table\"), Subtask(t, c), TaskPath(c, p)."});
  ASSERT_EQ(child.exit_code, 0) << child.describe();
  EXPECT_NE(child.out.find(",set-table/"), std::string::npos) << child.out;
  EXPECT_EQ(child.out.find("Task#"), std::string::npos) << child.out;
}

TEST_F(CheckIdentity, TruncatedLogIsAJUnitErrorWithWhereItBrokeInEveryReport) {
  const std::string whole = record("whole", 1);
  const std::string cut = record("cut", 2, {"--chunk-bytes", "4096"});
  fs::resize_file(cut, fs::file_size(cut) * 6 / 10);
  import(path("mixed.db"), {whole, cut});
  ProcessResult r = check(path("mixed.db"), {"--junit", path("junit.xml"), "--json", path("check.json"),
                                             "--markdown", path("check.md")});
  EXPECT_EQ(r.exit_code, 1) << r.describe();
  EXPECT_NE(r.out.find("set-table-2: log truncated"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 logs not read whole"), std::string::npos) << r.out;

  for (const char* xsd : {"junit.xsd", "jenkins-junit-10.xsd"}) {
    ProcessResult valid = run_shell("xmllint --noout --schema " + std::string(CRAMQ_SOURCE_DIR) +
                                    "/tests/report/" + xsd + " " + path("junit.xml") + " 2>&1");
    EXPECT_EQ(valid.exit_code, 0) << xsd << ": " << valid.out;
  }
  auto xpath = [&](const std::string& e) {
    std::string out = run_shell("xmllint --xpath \"" + e + "\" " + path("junit.xml") + " 2>&1").out;
    if (!out.empty() && out.back() == '\n') out.pop_back();
    return out;
  };
  EXPECT_EQ(xpath("string(/testsuites/@errors)"), "1");
  EXPECT_EQ(xpath("string(//testsuite[@name='set-table-2']/@file)"), cut);
  EXPECT_EQ(xpath("string(//testsuite[@name='set-table-1']/@file)"), whole);
  EXPECT_EQ(xpath("string(//testsuite[@name='set-table-2']/@errors)"), "1");
  EXPECT_EQ(xpath("string(//testsuite[@name='set-table-1']/@errors)"), "0");
  const std::string message =
      xpath("string(//testsuite[@name='set-table-2']/testcase[@name='log integrity']/error/@message)");
  EXPECT_EQ(message.rfind("truncated: ", 0), 0u) << message;
  EXPECT_NE(message.find("byte "), std::string::npos) << message;
  EXPECT_NE(message.find("events salvaged"), std::string::npos) << message;
  EXPECT_EQ(xpath("count(//testsuite[@name='set-table-1']/testcase[@name='log integrity'])"), "0");

  const nlohmann::json json = nlohmann::json::parse(read(path("check.json")));
  ASSERT_EQ(json["damaged"].size(), 1u) << json.dump(2);
  EXPECT_EQ(json["damaged"][0]["episode"], "set-table-2");
  EXPECT_EQ(json["damaged"][0]["file"], cut);
  EXPECT_EQ(json["damaged"][0]["integrity"], "truncated");
  EXPECT_GT(json["damaged"][0]["events"].get<std::int64_t>(), 0);
  const std::string md = read(path("check.md"));
  EXPECT_NE(md.find("not read whole"), std::string::npos) << md;
  EXPECT_NE(md.find("| set-table-2 |"), std::string::npos) << md;
}

// #15 item 4: each test case's time is its own: the time spent evaluating that rule on that episode,
// not a share of the rule's run over every episode. Episodes of different sizes (one long one of 50
// objects among short ones of one) take the rules different times; with shares every suite had the
// same time. A suite's time is the sum of its cases', and a rule's time in the JSON is its cases'
// times plus what its evaluations share.
TEST_F(CheckIdentity, EachTestCaseIsTimedOnItsOwnEpisodeAndSuitesSumTheirCases) {
  std::vector<std::string> shorts;
  for (int seed = 1; seed <= 4; ++seed)
    shorts.push_back(record("short-" + std::to_string(seed), seed, {"--objects", "1"}));
  const std::string db = path("runs.db");
  import(db, shorts);
  import(db, {record("long", 9, {"--objects", "50"})});  // imported last: evaluated last
  ProcessResult r =
      run_cramq({"check", db, "--junit", path("junit.xml"), "--json", path("check.json"), "-q"});
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.describe();
  ProcessResult valid = run_shell("xmllint --noout --schema " + std::string(CRAMQ_SOURCE_DIR) +
                                  "/tests/report/jenkins-junit-10.xsd " + path("junit.xml") + " 2>&1");
  EXPECT_EQ(valid.exit_code, 0) << valid.out;

  std::map<std::string, double> suite_time, case_sum;  // by episode name
  std::map<std::string, double> rule_sum;              // by rule, over episodes
  std::map<std::string, std::size_t> cases;
  std::istringstream xml(read(path("junit.xml")));
  std::string line, suite;
  while (std::getline(xml, line)) {
    const std::size_t open = line.find_first_not_of(' ');
    if (open == std::string::npos) continue;
    if (line.compare(open, 11, "<testsuite ") == 0) {
      suite = attribute(line, "name");
      suite_time[suite] = std::stod(attribute(line, "time"));
    } else if (line.compare(open, 10, "<testcase ") == 0) {
      const double t = std::stod(attribute(line, "time"));
      EXPECT_GE(t, 0.0) << line;
      case_sum[suite] += t;
      rule_sum[attribute(line, "name")] += t;
      ++cases[suite];
    }
  }
  ASSERT_EQ(suite_time.size(), 5u);
  ASSERT_TRUE(suite_time.count("set-table-9"));
  std::set<double> distinct;
  for (const auto& [name, t] : suite_time) {
    // Each printed time is rounded to the microsecond.
    EXPECT_NEAR(t, case_sum[name], 1e-6 * static_cast<double>(cases[name] + 1)) << name;
    EXPECT_GT(cases[name], 0u) << name;
    distinct.insert(t);
  }
  // Shares of each rule's one run over all episodes gave every suite the same time; each episode's
  // own evaluations do not. (Which episode takes longest is the engine test's, counted in VM steps:
  // wall-clock order is not stable on a loaded machine or under the sanitizers.)
  EXPECT_GT(distinct.size(), 1u);

  const nlohmann::json json = nlohmann::json::parse(read(path("check.json")));
  const nlohmann::json& timing = json["timing"];
  ASSERT_EQ(timing["rule_seconds"].size(), rule_sum.size()) << timing.dump(2);
  for (const auto& [rule, t] : rule_sum) {
    const double whole = timing["rule_seconds"][rule].get<double>();
    const double shared = timing["rule_shared_seconds"][rule].get<double>();
    EXPECT_GE(shared, 0.0) << rule;
    EXPECT_NEAR(whole, shared + t, 1e-5) << rule;
  }
}

}  // namespace
}  // namespace cramq::testing
