// `cramq diff` black-box on episodes recorded by `cramq record` (the built binary, CRAMQ_CLI_PATH).
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

struct ShellRun {
  std::string out;
  int rc = 0;
};

ShellRun shell(const std::string& command) {
  ShellRun r;
  FILE* pipe = ::popen(command.c_str(), "r");
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) r.out.append(buffer, n);
  const int status = ::pclose(pipe);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class DiffRecorded : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("cramq-diff-rec-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string record(const std::string& name, const std::string& args) {
    const std::string path = (dir_ / name).string();
    const ShellRun r = shell(std::string(CRAMQ_CLI_PATH) + " record " + args + " -o " + path + " 2>&1");
    EXPECT_EQ(r.rc, 0) << r.out;
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(DiffRecorded, SameScenarioAndSeedRecordedTwiceHasNoDifferences) {
  const auto a = record("a.cramlog", "--scenario set-table --seed 3");
  const auto b = record("b.cramlog", "--scenario set-table --seed 3");
  const ShellRun r = shell(std::string(CRAMQ_CLI_PATH) + " diff " + a + " " + b + " 2>&1");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("no differences"), std::string::npos) << r.out;
}

TEST_F(DiffRecorded, SameObjectTwiceBugIsOneAddedPlaceAndNoChangedOutcomes) {
  const auto clean = record("clean.cramlog", "--scenario set-table --seed 3");
  const auto bug = record("bug.cramlog", "--scenario set-table --seed 3 --bug same-object-twice");
  const ShellRun r = shell(std::string(CRAMQ_CLI_PATH) + " diff " + clean + " " + bug + " --json");
  EXPECT_EQ(r.rc, 1) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto& counts = j["counts"];
  EXPECT_EQ(counts["added"], 1) << r.out;
  EXPECT_EQ(counts["missing"], 0) << r.out;
  EXPECT_EQ(counts["outcome"], 0) << r.out;
  EXPECT_EQ(counts["failures"], 0) << r.out;
  const auto& first = j["pairs"][0]["differences"][0];
  EXPECT_EQ(first["category"], "added");
  EXPECT_NE(first["subject"].get<std::string>().find("Achieve(ObjectPlacedAt(Cup1, Counter))"),
            std::string::npos);
  // The extra place leaves Cup1 somewhere else at the end.
  EXPECT_GT(counts["occasions"].get<int>(), 0);
  // Only the categories asked for decide the exit status.
  EXPECT_EQ(
      shell(std::string(CRAMQ_CLI_PATH) + " diff " + clean + " " + bug + " --fail-on outcome,failures").rc,
      0);
}

}  // namespace
