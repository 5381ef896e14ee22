// #16 item 2: answers readable in tables and exact for programs, on a log `cramq record` wrote: poses
// as `(x, y, z) yaw θ°` with --precision, times as integer ns in CSV/JSON (formatted with
// --time-text), poses as their seven numbers, JSON keys in column order, tables cut to the terminal's
// width (not with --wide), and a time compared with a bare number refused with the fix.
#include <algorithm>
#include <cmath>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/cli_runner.h"
#include "common/temp_dir.h"
#include "cramq/core/readable.h"
#include "query_command.h"

namespace cramq::testing {
namespace {

// Where the robot was when each top-level task ended: one pose sample (PositionX keeps the poses, not
// the place atoms that Loc(Robot, p) also binds) and one time per episode.
const std::string kWhereAtEnd = "?- TopLevel(tt), TaskEnd(tt, e), Holds(Loc(Robot, p), e), PositionX(p, x).";

class ReadableValues : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    log_ = new std::string(dir_->file("set-table-3.cramlog"));
    const ProcessResult record = run_cramq({"record", "--scenario", "set-table", "--seed", "3", "-o", *log_});
    ASSERT_EQ(record.exit_code, 0) << record.describe();
    db_ = new std::string(dir_->file("episodes.db"));
    const ProcessResult import = run_cramq({"import", "-d", *db_, *log_});
    ASSERT_EQ(import.exit_code, 0) << import.describe();
  }
  static void TearDownTestSuite() {
    delete log_;
    delete db_;
    delete dir_;
  }
  static nlohmann::json json_rows(const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {"query", "-d", *db_, "--format", "json", "-e", kWhereAtEnd};
    args.insert(args.end(), extra.begin(), extra.end());
    const ProcessResult r = run_cramq(args);
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    return nlohmann::json::parse(r.out)["rows"];
  }
  static TempDir* dir_;
  static std::string* log_;
  static std::string* db_;
};
TempDir* ReadableValues::dir_ = nullptr;
std::string* ReadableValues::log_ = nullptr;
std::string* ReadableValues::db_ = nullptr;

std::string fixed(double v, int decimals) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(decimals);
  s << (std::fabs(v) < 0.5 * std::pow(10.0, -decimals) ? 0.0 : v);
  return s.str();
}

TEST_F(ReadableValues, JsonHasKeysInColumnOrderTimesAsNsAndPosesAsNumbers) {
  ASSERT_EQ(json_rows().size(), 1u);  // one top-level task
  const ProcessResult raw = run_cramq({"query", "-d", *db_, "--format", "jsonl", "-e", kWhereAtEnd});
  ASSERT_EQ(raw.exit_code, 0) << raw.describe();
  const nlohmann::ordered_json line = nlohmann::ordered_json::parse(raw.out);  // keeps the printed order
  std::vector<std::string> keys;
  for (auto it = line.begin(); it != line.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"episode", "tt", "e", "p", "x"}));
  ASSERT_TRUE(line["e"].is_number_integer()) << raw.out;
  EXPECT_GT(line["e"].get<std::int64_t>(), 1'000'000'000);  // an episode lasts seconds: ns, not s
  ASSERT_TRUE(line["p"].is_object()) << raw.out;
  for (const char* k : {"x", "y", "z", "qx", "qy", "qz", "qw"}) EXPECT_TRUE(line["p"][k].is_number()) << k;
  double norm = 0;
  for (const char* k : {"qx", "qy", "qz", "qw"})
    norm += line["p"][k].get<double>() * line["p"][k].get<double>();
  EXPECT_NEAR(std::sqrt(norm), 1.0, 1e-9);  // a unit quaternion: the fields are the rotation, in their places
}

TEST_F(ReadableValues, TableShowsPositionAndYawWithThePrecisionAsked) {
  const nlohmann::json p = json_rows()[0]["p"];
  const double qw = p["qw"], qx = p["qx"], qy = p["qy"], qz = p["qz"];
  const double yaw = std::atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz)) * 180 / M_PI;
  for (int precision : {3, 1, 0}) {
    std::vector<std::string> args = {"query", "-d", *db_, "-e", kWhereAtEnd};
    if (precision != 3) args.insert(args.end(), {"--precision", std::to_string(precision)});
    const ProcessResult r = run_cramq(args);
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    const std::string expected = "(" + fixed(p["x"], precision) + ", " + fixed(p["y"], precision) + ", " +
                                 fixed(p["z"], precision) + ") yaw " + fixed(yaw, 1) + "\u00b0";
    EXPECT_NE(r.out.find(expected), std::string::npos) << expected << "\n" << r.out;
    EXPECT_EQ(r.out.find("Pose("), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("s  "), std::string::npos) << r.out;  // the time formatted (`12.345s`)
  }
  EXPECT_NE(run_cramq({"query", "-d", *db_, "-e", kWhereAtEnd, "--precision", "18"}).exit_code, 0);
}

TEST_F(ReadableValues, CsvFlattensPosesAndAddsTimeTextOnRequest) {
  const nlohmann::json row = json_rows()[0];
  const ProcessResult csv = run_cramq({"query", "-d", *db_, "--format", "csv", "-e", kWhereAtEnd});
  ASSERT_EQ(csv.exit_code, 0) << csv.describe();
  const std::string header = csv.out.substr(0, csv.out.find('\n'));
  EXPECT_EQ(header, "episode,tt,e,p,p.x,p.y,p.z,p.qx,p.qy,p.qz,p.qw,x");
  EXPECT_NE(csv.out.find("," + std::to_string(row["e"].get<std::int64_t>()) + ","), std::string::npos)
      << csv.out;
  EXPECT_NE(csv.out.find(row["p"]["x"].dump()), std::string::npos) << csv.out;  // full precision
  const ProcessResult text =
      run_cramq({"query", "-d", *db_, "--format", "csv", "--time-text", "-e", kWhereAtEnd});
  EXPECT_EQ(text.out.substr(0, text.out.find('\n')),
            "episode,tt,e,e_text,p,p.x,p.y,p.z,p.qx,p.qy,p.qz,p.qw,x");
  EXPECT_TRUE(std::regex_search(text.out, std::regex(",[0-9]+,[0-9]+\\.[0-9]{3}s,"))) << text.out;
}

TEST_F(ReadableValues, CsvColumnsDoNotDependOnTheFirstRowWhenAColumnMixesPlacesAndPoses) {
  // Loc(Robot, p) binds p to the place atom of an occasion and to the pose sample.
  const ProcessResult csv = run_cramq({"query", "-d", *db_, "--format", "csv", "-e",
                                       "?- TopLevel(tt), TaskEnd(tt, e), Holds(Loc(Robot, p), e)."});
  ASSERT_EQ(csv.exit_code, 0) << csv.describe();
  std::istringstream lines(csv.out);
  std::string header, first, second;
  std::getline(lines, header);
  std::getline(lines, first);
  std::getline(lines, second);
  EXPECT_EQ(header, "episode,tt,e,p,p.x,p.y,p.z,p.qx,p.qy,p.qz,p.qw");
  const std::string& place = first.find("Pose(") == std::string::npos ? first : second;
  const std::string& pose = first.find("Pose(") == std::string::npos ? second : first;
  EXPECT_EQ(std::count(place.begin(), place.end(), ','), 10) << place;
  EXPECT_EQ(place.substr(place.size() - 7), ",,,,,,,") << place;  // no numbers for a place
  EXPECT_TRUE(std::regex_search(pose, std::regex("\"Pose\\(.*\\)\"(,-?[0-9.e-]+){7}$"))) << pose;
}

TEST_F(ReadableValues, PosesInsideTermsAreReadableInTables) {
  // A goal term that carries a pose: readable inside the term, other numbers untouched.
  EXPECT_EQ(readable_poses("Achieve(Loc(Robot, Pose(1.5, -2.25, 0, 1, 0, 0, 0)))", 2),
            "Achieve(Loc(Robot, (1.50, -2.25, 0.00) yaw 0.0\u00b0))");
  EXPECT_EQ(readable_poses("MyPose(1, 2, 3, 4, 5, 6, 7)", 2), "MyPose(1, 2, 3, 4, 5, 6, 7)");
  EXPECT_EQ(readable_poses("Pose(1, 2)", 2), "Pose(1, 2)");  // not a pose: left as written
  // A quarter turn about z (qw = qz = sqrt(1/2)) is 90 degrees; a half turn is 180, never -180.
  EXPECT_EQ(readable_pose({0, 0, 0, std::sqrt(0.5), 0, 0, std::sqrt(0.5)}, 1),
            "(0.0, 0.0, 0.0) yaw 90.0\u00b0");
  EXPECT_EQ(readable_pose({0, 0, 0, 0, 0, 0, 1}, 0), "(0, 0, 0) yaw 180.0\u00b0");
  EXPECT_EQ(readable_pose({-0.0001, 0, 0, 1, 0, 0, 0}, 3),
            "(0.000, 0.000, 0.000) yaw 0.0\u00b0");  // no -0.000
}

TEST_F(ReadableValues, WideTablesAreCutToTheTerminalUnlessWide) {
  cli::QueryOptions options;
  options.db = *db_;
  options.expression = "?- TaskGoal(t, g), TaskEnd(t, e).";
  options.columns = 50;
  std::ostringstream out, err;
  ASSERT_EQ(cli::run_query(options, out, err), 0) << err.str();
  std::istringstream lines(out.str());
  bool cut = false;
  for (std::string line; std::getline(lines, line);) {
    EXPECT_LE(display_columns(line), 50u) << line;
    cut = cut || line.find("\u2026") != std::string::npos;
  }
  EXPECT_TRUE(cut) << out.str();
  options.wide = true;
  std::ostringstream wide;
  ASSERT_EQ(cli::run_query(options, wide, err), 0) << err.str();
  EXPECT_EQ(wide.str().find("\u2026"), std::string::npos);
  EXPECT_GT(wide.str().size(), out.str().size());
  // A pipe is never cut: the real binary's output has the full goals.
  const ProcessResult piped =
      run_cramq({"query", "-d", *db_, "-e", options.expression},
                ProcessOptions{std::nullopt, std::chrono::minutes(2), {"COLUMNS=50"}});
  EXPECT_EQ(piped.out, wide.str());
}

TEST_F(ReadableValues, CountsAreJsonIntegers) {
  const ProcessResult r =
      run_cramq({"query", "-d", *db_, "--format", "jsonl", "-e", "Tasks(count(t)) :- Task(t). ?- Tasks(n)."});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  const nlohmann::json row = nlohmann::json::parse(r.out);
  ASSERT_TRUE(row["n"].is_number_integer()) << r.out;  // `921`, not `921.0`
  const ProcessResult tasks = run_cramq({"query", "-d", *db_, "--format", "csv", "-e", "?- Task(t)."});
  const auto lines = std::count(tasks.out.begin(), tasks.out.end(), '\n');
  EXPECT_EQ(row["n"].get<std::int64_t>(), lines - 1);
}

TEST_F(ReadableValues, ATimeComparedWithABareNumberIsRefusedWithTheFix) {
  const ProcessResult bare = run_cramq({"query", "-d", *db_, "-e", "?- TaskEnd(t, e), e > 100."});
  EXPECT_EQ(bare.exit_code, 2) << bare.describe();
  EXPECT_NE(bare.err.find("error[E054]"), std::string::npos) << bare.err;
  EXPECT_NE(bare.err.find("`e > 100ms`"), std::string::npos) << bare.err;
  const ProcessResult left = run_cramq({"query", "-d", *db_, "-e", "?- TaskEnd(t, e), 2.5 < e."});
  EXPECT_NE(left.err.find("`2.5ms < e`"), std::string::npos) << left.err;
  // With a unit, and against zero, the comparison stands; 100 ms and 100,000,000 ns are one time.
  const ProcessResult ms =
      run_cramq({"query", "-d", *db_, "--format", "csv", "-e", "?- TaskEnd(t, e), e > 100ms."});
  const ProcessResult ns =
      run_cramq({"query", "-d", *db_, "--format", "csv", "-e", "?- TaskEnd(t, e), e > 100000000ns."});
  EXPECT_EQ(ms.exit_code, 0) << ms.describe();
  EXPECT_EQ(ms.out, ns.out);
  EXPECT_EQ(run_cramq({"query", "-d", *db_, "-e", "?- TaskEnd(t, e), e > 0."}).exit_code, 0);
}

}  // namespace
}  // namespace cramq::testing
