// `cramq record`, in-process through run_cli and black-box through the built binary.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "cli.h"
#include "common/cli_runner.h"
#include "decoded_log.h"
#include "exit_codes.h"

namespace cramq::cli {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("cramq_record_" + name);
  fs::remove_all(p);
  return p;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(RecordCommand, RecordsOneEpisodeToAFile) {
  const fs::path dir = temp_dir("one");
  fs::create_directories(dir);
  const std::string path = (dir / "episode.cramlog").string();
  std::ostringstream out, err;
  const int code =
      run_cli({"cramq", "record", "--scenario", "fetch-cup", "--seed", "3", "--pose-rate", "10", "-o", path},
              out, err);
  EXPECT_EQ(code, kExitOk) << err.str();
  EXPECT_EQ(err.str(), "");
  EXPECT_NE(out.str().find("recorded fetch-cup-3 -> "), std::string::npos) << out.str();
  auto d = exec::testing::decode_log(path);
  EXPECT_EQ(d.stats.integrity, log::Integrity::kComplete);
  ASSERT_EQ(d.top_level().size(), 1u);
  EXPECT_EQ(d.top_level()[0]->name, "fetch-cup");
  fs::remove_all(dir);
}

TEST(RecordCommand, SeveralEpisodesGoToADirectoryOneFileEach) {
  const fs::path dir = temp_dir("many");
  std::ostringstream out, err;
  const int code = run_cli({"cramq", "record", "--scenario", "set-table", "--seed", "10", "--episodes", "3",
                            "--objects", "2", "--pose-rate", "10", "-o", dir.string()},
                           out, err);
  EXPECT_EQ(code, kExitOk) << err.str();
  for (const char* name : {"set-table-10.cramlog", "set-table-11.cramlog", "set-table-12.cramlog"}) {
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  }
  EXPECT_NE(out.str().find("recorded 3 episodes"), std::string::npos) << out.str();
  EXPECT_NE(slurp(dir / "set-table-10.cramlog"), slurp(dir / "set-table-11.cramlog"));
  fs::remove_all(dir);
}

TEST(RecordCommand, EpisodesWithABugAreNamedAfterIt) {
  const fs::path dir = temp_dir("bugdir");
  std::ostringstream out, err;
  const int code =
      run_cli({"cramq", "record", "--scenario", "set-table", "--seed", "5", "--episodes", "2", "--objects",
               "2", "--pose-rate", "10", "--bug", "same-object-twice", "-o", dir.string()},
              out, err);
  EXPECT_EQ(code, kExitOk) << err.str();
  for (const char* name :
       {"set-table-5-same-object-twice.cramlog", "set-table-6-same-object-twice.cramlog"}) {
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  }
  std::ostringstream one_out, one_err;
  const std::string one = (dir / "one.cramlog").string();
  EXPECT_EQ(run_cli({"cramq", "record", "--scenario", "set-table", "--seed", "5", "--objects", "2",
                     "--pose-rate", "10", "--bug", "same-object-twice", "-o", one},
                    one_out, one_err),
            kExitOk)
      << one_err.str();
  EXPECT_NE(one_out.str().find("recorded set-table-5-same-object-twice -> "), std::string::npos)
      << one_out.str();
  fs::remove_all(dir);
}

TEST(RecordCommand, BadOptionsAreOneLineAndBadInput) {
  std::ostringstream out, err;
  EXPECT_EQ(run_cli({"cramq", "record", "--scenario", "make-coffee", "-o", "/tmp/x.cramlog"}, out, err),
            kExitBadInput);
  EXPECT_EQ(err.str(), "cramq record: unknown scenario 'make-coffee' (set-table, clean-table, fetch-cup)\n");
  std::ostringstream out2, err2;
  EXPECT_EQ(run_cli({"cramq", "record", "--scenario", "set-table", "--perception-miss", "2", "-o",
                     "/tmp/x.cramlog"},
                    out2, err2),
            kExitBadInput);
  EXPECT_NE(err2.str().find("--perception-miss"), std::string::npos);
  EXPECT_FALSE(fs::exists("/tmp/x.cramlog"));
}

TEST(RecordCommand, UnwritableOutputIsAFailureWithThePath) {
  std::ostringstream out, err;
  const int code = run_cli(
      {"cramq", "record", "--scenario", "set-table", "--pose-rate", "10", "-o", "/nonexistent-dir/x.cramlog"},
      out, err);
  EXPECT_NE(code, kExitOk);
  EXPECT_NE(err.str().find("/nonexistent-dir/x.cramlog"), std::string::npos) << err.str();
}

TEST(SampleLogs, CommittedFilesEqualFreshlyRegeneratedOnes) {
  const fs::path dir = temp_dir("samples");
  const cramq::testing::ProcessResult made = cramq::testing::run_process(
      {"/bin/bash", "tools/make-sample-logs.sh", cramq::testing::cramq_path(), dir.string()});
  ASSERT_EQ(made.exit_code, 0) << made.describe();
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const fs::path committed = fs::path("sample_logs") / entry.path().filename();
    ASSERT_TRUE(fs::exists(committed)) << committed << " is regenerated but not committed";
    EXPECT_TRUE(slurp(committed) == slurp(entry.path())) << committed << " differs from a fresh regeneration";
    EXPECT_LT(fs::file_size(committed), 300u * 1024u) << committed;
    ++compared;
  }
  EXPECT_EQ(compared, 5);
  fs::remove_all(dir);
}

TEST(SampleLogs, CrashedLogIsTruncatedAndSalvaged) {
  auto d = exec::testing::decode_log("sample_logs/set-table-crashed.cramlog");
  EXPECT_EQ(d.stats.integrity, log::Integrity::kTruncated);
  EXPECT_GT(d.stats.chunks_read, 1u);
  EXPECT_GT(d.tasks.size(), 20u);
  bool open_task = false;
  for (const auto& [id, t] : d.tasks) open_task = open_task || t.end == kOpenEnd;
  EXPECT_TRUE(open_task);  // the crash came while tasks were running
}

// The reference answers of the paper's four queries that sample_logs/README.md states, computed from
// the decoded records (the datalog tests check the same answers through the query engine).
TEST(SampleLogs, ReferenceAnswersMatchThisReadme) {
  using V = std::vector<std::string>;
  struct Expected {
    const char* name;
    V q1, q2, q3, q4;
  };
  const std::vector<Expected> expected = {
      {"set-table-clean",
       {"Bowl1 at Sink", "Cup1 at Counter", "Plate1 at Counter"},
       {"Bowl1", "Cup1"},
       {},
       {}},
      {"set-table-recovered",
       {"Bowl1 at Cupboard", "Bowl1 at Cupboard", "Cup1 at Stove", "Cup1 at Stove", "Plate1 at Counter",
        "Plate1 at Counter"},
       {"Bowl1", "Cup1"},
       {},
       {"ManipulationFailed by grasp at (-0.25, 2.20)", "ManipulationFailed by grasp at (-1.30, 2.50)",
        "ManipulationFailed by grasp at (-1.30, 2.50)", "ManipulationFailed by grasp at (-1.30, 2.50)",
        "ManipulationFailed by grasp at (-1.30, 2.50)", "ManipulationFailed by grasp at (2.75, 2.20)",
        "ManipulationFailed by grasp at (2.75, 2.20)", "NavigationFailed by move-base at (1.70, 1.00)",
        "ObjectNotFound by perceive at (0.00, 2.20)", "ObjectNotFound by perceive at (3.00, 2.20)"}},
      {"set-table-bug",
       {"Bowl1 at Sink", "Cup1 at Counter", "Cup1 at Table", "Plate1 at Counter"},
       {"Bowl1", "Cup1"},
       {"Achieve(ObjectPlacedAt(Cup1, Table))"},
       {}},
      {"clean-table",
       {"Butter1 at Table", "Butter1 at Table", "Butter1 at Table", "Butter1 at Table"},
       {},
       {"Achieve(ObjectPlacedAt(Butter1, Fridge))"},
       {"ObjectNotFound by perceive at (1.70, 0.75)", "ObjectNotFound by perceive at (1.70, 1.00)",
        "ObjectNotFound by perceive at (1.70, 1.25)", "ObjectNotFound by perceive at (1.70, 1.50)"}},
      {"set-table-crashed", {"Cup1 at Counter", "Plate1 at Cupboard"}, {"Cup1"}, {}, {}},
  };
  for (const Expected& e : expected) {
    auto d = exec::testing::decode_log(std::string("sample_logs/") + e.name + ".cramlog");
    EXPECT_EQ(d.q1_navigated_to_grasp(), e.q1) << e.name;
    EXPECT_EQ(d.q2_grasped_green(), e.q2) << e.name;
    EXPECT_EQ(d.unachieved_goals(), e.q3) << e.name;
    EXPECT_EQ(d.q4_robot_at_failure(), e.q4) << e.name;
  }
}

}  // namespace
}  // namespace cramq::cli
