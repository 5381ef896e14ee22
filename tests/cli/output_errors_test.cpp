// #14 item 11: a lost write is a failure. Every command that prints to standard output exits 3 when
// that output cannot be written (/dev/full, a full disk), naming where it went; files written with
// -o/--junit/... name their own path and leave neither a 0-byte file nor a temporary behind.
// Through the real CLI (common/cli_runner.h).
#include <sys/mount.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/cli_runner.h"
#include "common/temp_dir.h"

namespace cramq::testing {
namespace {

namespace fs = std::filesystem;

const std::string kLog = std::string(CRAMQ_SOURCE_DIR) + "/sample_logs/set-table-recovered.cramlog";
const std::string kOtherLog = std::string(CRAMQ_SOURCE_DIR) + "/sample_logs/set-table-clean.cramlog";

class OutputErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = dir_.file("episodes.db");
    const ProcessResult imported = run_cramq({"import", "-d", db_, kLog, kOtherLog});
    ASSERT_EQ(imported.exit_code, 0) << imported.describe();
  }
  // `args` with standard output sent to /dev/full.
  ProcessResult to_dev_full(const std::vector<std::string>& args) {
    std::string line;
    for (const std::string& a : args) line += shell_quote(a) + " ";
    return run_cramq_shell(line + ">/dev/full");
  }
  TempDir dir_;
  std::string db_;
};

// Every file and directory under `dir`, by name.
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST_F(OutputErrors, EveryCommandPrintingToAFullStandardOutputExits3NamingIt) {
  const std::vector<std::vector<std::string>> commands = {
      {"query", db_, "--no-lib", "-e", "?- Task(t)."},
      {"query", db_, "--no-lib", "--format", "csv", "-e", "?- Task(t)."},
      {"query", db_, "--no-lib", "--format", "json", "-e", "?- Task(t)."},
      {"query", db_, "--no-lib", "--format", "jsonl", "-e", "?- Task(t)."},
      {"query", db_, "--no-lib", "--sql", "-e", "?- Task(t)."},
      {"query", kLog, "--no-lib", "-e", "?- Task(t)."},
      {"info", kLog},
      {"info", "--json", kLog},
      {"verify", kLog},
      {"dump", kLog},
      {"timeline", "-d", db_, "set-table-4"},
      {"export", "--prolog", db_},
      {"check", db_},
      {"diff", kLog, kOtherLog},
  };
  for (const auto& args : commands) {
    const ProcessResult r = to_dev_full(args);
    const std::string what = args[0] + " " + args[1];
    EXPECT_EQ(r.exit_code, 3) << what << "\n" << r.describe();
    EXPECT_NE(r.err.find("cramq " + args[0] +
                         ": standard output (/dev/full): cannot write: No space left on device"),
              std::string::npos)
        << what << "\n"
        << r.err;
  }
}

TEST_F(OutputErrors, OutputFilesOnAFullDeviceNameTheirPathAndLeaveNothingBehind) {
  // Through a symlink: a regression that renames a temporary over the output (as export did) then
  // replaces the link, not /dev/full itself, which run as root it would turn into a regular file.
  const std::string out = dir_.file("full-device");
  fs::create_symlink("/dev/full", out);
  const std::vector<std::vector<std::string>> commands = {
      {"dump", kLog, "-o", out},
      {"export", "--prolog", db_, "-o", out},
      {"timeline", "-d", db_, "set-table-4", "-o", out},
      {"check", db_, "--junit", out},
  };
  for (const auto& args : commands) {
    const ProcessResult r = run_cramq(args);
    EXPECT_EQ(r.exit_code, 3) << args[0] << "\n" << r.describe();
    EXPECT_NE(r.err.find("cramq " + args[0] + ": " + out + ": cannot write: No space left on device"),
              std::string::npos)
        << args[0] << "\n"
        << r.err;
    EXPECT_TRUE(fs::is_symlink(out)) << args[0] << " replaced the output instead of writing to it";
  }
}

TEST_F(OutputErrors, OutputFilesInAMissingDirectoryNameTheirPath) {
  const std::string out = dir_.file("missing/out.txt");
  const std::vector<std::vector<std::string>> commands = {{"dump", kLog, "-o", out},
                                                          {"check", db_, "--junit", out}};
  for (const auto& args : commands) {
    const ProcessResult r = run_cramq(args);
    EXPECT_EQ(r.exit_code, 3) << r.describe();
    EXPECT_NE(r.err.find(out + ": cannot create: No such file or directory"), std::string::npos) << r.err;
  }
}

// A real file system that fills up: a 256 KiB tmpfs (needs root to mount; skipped otherwise).
TEST_F(OutputErrors, AFullDiskLeavesNoPartialOrTemporaryFiles) {
  const fs::path mount_point = dir_.path() / "full";
  fs::create_directories(mount_point);
  if (::mount("tmpfs", mount_point.c_str(), "tmpfs", 0, "size=256k") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs (not root)";
  }
  struct Unmount {
    const fs::path& path;
    ~Unmount() { ::umount(path.c_str()); }
  } unmount{mount_point};
  {
    // Fill it to the last block.
    std::ofstream filler(mount_point / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    while (filler << block && filler.flush()) {
    }
  }
  const std::vector<std::string> before = listing(mount_point);
  const std::string out = (mount_point / "out").string();
  const std::vector<std::vector<std::string>> commands = {
      {"dump", kLog, "-o", out},
      {"export", "--prolog", db_, "-o", out},
      {"timeline", "-d", db_, "set-table-4", "-o", out},
      {"check", db_, "--json", out},
  };
  for (const auto& args : commands) {
    const ProcessResult r = run_cramq(args);
    EXPECT_EQ(r.exit_code, 3) << args[0] << "\n" << r.describe();
    EXPECT_NE(r.err.find(out + ": cannot "), std::string::npos) << args[0] << "\n" << r.err;
    EXPECT_EQ(listing(mount_point), before) << args[0] << " left files behind";
  }
  // Standard output redirected into the full file system.
  const ProcessResult r =
      run_cramq_shell("query " + shell_quote(db_) + " --no-lib -e '?- Task(t).' >" + shell_quote(out));
  EXPECT_EQ(r.exit_code, 3) << r.describe();
  EXPECT_NE(r.err.find("standard output (" + out + "): cannot write: No space left on device"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace cramq::testing
