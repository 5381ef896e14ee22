// `cramq record` streams byte-deterministic logs (#20 item 4): identical runs write identical bytes,
// and a recorder killed with SIGKILL mid-episode leaves a file that is a byte prefix of the complete
// recording, which `cramq verify` reports as truncated (exit 1) and `cramq import` salvages up to the
// last chunk written (exit 0, a warning).
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli_runner.h"
#include "log_test_util.h"

namespace cramq::log::testing {
namespace {

using cramq::testing::ProcessResult;
using cramq::testing::run_cramq;

// A long episode in small chunks: a few hundred chunks, so that stopping after the third is mid-episode.
std::vector<std::string> record_args(const std::string& out) {
  return {"record",      "--scenario", "set-table",     "--seed", "5",  "--objects", "6",
          "--pose-rate", "200",        "--chunk-bytes", "4096",   "-o", out};
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// Runs `cramq record` with the test hook that stops it after `chunks` record chunks are in the file,
// waits until it has stopped, then kills it with SIGKILL. False when it did not stop (it exited).
bool record_and_kill(const std::vector<std::string>& args, int chunks) {
  const std::string stop = std::to_string(chunks);
  const std::string cramq = cramq::testing::cramq_path();
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(cramq.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = fork();
  if (pid == 0) {
    setenv("CRAMQ_TEST_STOP_AFTER_CHUNKS", stop.c_str(), 1);
    execv(cramq.c_str(), argv.data());
    _exit(127);
  }
  if (pid < 0) return false;
  int status = 0;
  if (waitpid(pid, &status, WUNTRACED) != pid) return false;
  if (!WIFSTOPPED(status)) return false;
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

TEST(RecordCli, IdenticalRunsWriteIdenticalBytes) {  // #20 item 4
  TempDir dir;
  ProcessResult a = run_cramq(record_args(dir.file("a.cramlog")));
  ProcessResult b = run_cramq(record_args(dir.file("b.cramlog")));
  ASSERT_EQ(a.exit_code, 0) << a.describe();
  ASSERT_EQ(b.exit_code, 0) << b.describe();
  const std::vector<std::uint8_t> bytes = read_bytes(dir.file("a.cramlog"));
  EXPECT_GT(bytes.size(), 50'000u);
  EXPECT_TRUE(bytes == read_bytes(dir.file("b.cramlog")));
  // The default chunk size too, and several episodes to a directory.
  ProcessResult c =
      run_cramq({"record", "--scenario", "clean-table", "--episodes", "2", "-o", dir.file("c")});
  ProcessResult d =
      run_cramq({"record", "--scenario", "clean-table", "--episodes", "2", "-o", dir.file("d")});
  ASSERT_EQ(c.exit_code, 0) << c.describe();
  ASSERT_EQ(d.exit_code, 0) << d.describe();
  for (const auto& entry : std::filesystem::directory_iterator(dir.file("c"))) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(read_bytes(entry.path().string()) == read_bytes(dir.file("d") + "/" + name)) << name;
  }
}

TEST(RecordCli, KilledMidEpisodeLeavesThePrefixUpToTheLastChunkWritten) {  // #20 item 4
  TempDir dir;
  const std::string full = dir.file("full.cramlog");
  const std::string killed = dir.file("killed.cramlog");
  ProcessResult r = run_cramq(record_args(full));
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  ASSERT_TRUE(record_and_kill(record_args(killed), 3)) << "cramq record did not stop after 3 chunks";

  // Byte for byte the start of the complete recording: the header and three whole chunks.
  const std::vector<std::uint8_t> whole = read_bytes(full);
  const std::vector<std::uint8_t> part = read_bytes(killed);
  ASSERT_GT(part.size(), 0u);
  ASSERT_LT(part.size(), whole.size() / 10) << "not mid-episode";
  EXPECT_TRUE(std::equal(part.begin(), part.end(), whole.begin()));

  ProcessResult v = run_cramq({"verify", killed});
  EXPECT_EQ(v.exit_code, 1) << v.describe();
  EXPECT_NE(v.out.find(killed + ": truncated ("), std::string::npos) << v.out;
  EXPECT_NE(v.out.find(", 3 chunks"), std::string::npos) << v.out;

  // Every event of the three chunks is there, in order: the dump is a prefix of the full one's.
  ProcessResult part_dump = run_cramq({"dump", killed});
  ProcessResult whole_dump = run_cramq({"dump", full});
  ASSERT_EQ(whole_dump.exit_code, 0) << whole_dump.describe();
  const std::vector<std::string> part_lines = lines(part_dump.out);
  const std::vector<std::string> whole_lines = lines(whole_dump.out);
  ASSERT_GT(part_lines.size(), 100u) << part_dump.describe();
  ASSERT_LT(part_lines.size(), whole_lines.size());
  for (std::size_t i = 0; i < part_lines.size(); ++i) ASSERT_EQ(part_lines[i], whole_lines[i]) << i;

  ProcessResult imp = run_cramq({"import", "-v", "-d", dir.file("db.sqlite"), killed});
  EXPECT_EQ(imp.exit_code, 0) << imp.describe();
  EXPECT_NE(imp.out.find(", truncated\n"), std::string::npos) << imp.out;
  EXPECT_NE(imp.err.find("cramq import: warning: " + killed + ": "), std::string::npos) << imp.err;
}

}  // namespace
}  // namespace cramq::log::testing
