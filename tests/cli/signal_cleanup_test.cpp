// #14 item 15: SIGINT, SIGTERM or SIGHUP while `cramq query DIR` imports logs into its scratch
// database, or while `cramq info -` spools a pipe, leaves no file in $TMPDIR, and the process still
// ends by that signal (its status says so). The child is started with every one of these signals at
// its default disposition (a shell would start a background job with SIGINT ignored).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/cli_runner.h"
#include "common/temp_dir.h"

extern char** environ;

namespace cramq::testing {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  return names;
}

// Starts cramq with `args`, TMPDIR=`tmpdir`, standard input from `stdin_fd` (or /dev/null), output
// discarded; SIGINT, SIGTERM and SIGHUP at their defaults.
pid_t spawn_cramq(const std::vector<std::string>& args, const std::string& tmpdir, int stdin_fd) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (stdin_fd >= 0) {
    posix_spawn_file_actions_adddup2(&actions, stdin_fd, STDIN_FILENO);
  } else {
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  }
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults, none;
  sigemptyset(&defaults);
  sigemptyset(&none);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&defaults, sig);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  std::vector<std::string> argv_text = {cramq_path()};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_text = {"TMPDIR=" + tmpdir};
  for (char** e = environ; *e != nullptr; ++e)
    if (std::string(*e).rfind("TMPDIR=", 0) != 0) env_text.emplace_back(*e);
  std::vector<char*> env;
  for (std::string& e : env_text) env.push_back(e.data());
  env.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, &attr, argv.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  return rc == 0 ? pid : -1;
}

// Waits until `dir` holds a file whose name starts with `prefix` (at most a minute).
bool wait_for_file(const std::string& dir, const std::string& prefix) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while (std::chrono::steady_clock::now() < end) {
    for (const std::string& name : files_in(dir))
      if (name.rfind(prefix, 0) == 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

class SignalCleanupTest : public ::testing::TestWithParam<int> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    // Enough episodes that the import into the scratch database takes a while.
    const ProcessResult record = run_cramq({"record", "--scenario", "clean-table", "--objects", "12",
                                            "--episodes", "40", "-o", dir_->file("runs"), "-q"});
    ASSERT_EQ(record.exit_code, 0) << record.describe();
  }
  static void TearDownTestSuite() { delete dir_; }
  static TempDir* dir_;
};
TempDir* SignalCleanupTest::dir_ = nullptr;

TEST_P(SignalCleanupTest, QueryOnLogsRemovesItsScratchDatabase) {
  const int sig = GetParam();
  const TempDir tmp_dir;
  const std::string tmp = tmp_dir.path().string();
  const pid_t pid = spawn_cramq({"query", dir_->file("runs"), "-e", "?- Task(t)."}, tmp, -1);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(wait_for_file(tmp, "cramq-"));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // in the middle of the import
  ::kill(pid, sig);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "status " << status;
  EXPECT_TRUE(files_in(tmp).empty()) << files_in(tmp).front();
}

TEST_P(SignalCleanupTest, InfoOnAPipeRemovesItsSpooledInput) {
  const int sig = GetParam();
  const TempDir tmp_dir;
  const std::string tmp = tmp_dir.path().string();
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const pid_t pid = spawn_cramq({"info", "-"}, tmp, pipe_fds[0]);
  ::close(pipe_fds[0]);
  ASSERT_GT(pid, 0);
  ASSERT_EQ(::write(pipe_fds[1], "CRAMLOG", 7), 7);  // the pipe stays open: cramq is still reading
  ASSERT_TRUE(wait_for_file(tmp, "cramq-stdin-"));
  ::kill(pid, sig);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ::close(pipe_fds[1]);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "status " << status;
  EXPECT_TRUE(files_in(tmp).empty()) << files_in(tmp).front();
}

INSTANTIATE_TEST_SUITE_P(EndingSignals, SignalCleanupTest, ::testing::Values(SIGINT, SIGTERM, SIGHUP),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return std::string(param.param == SIGINT    ? "SIGINT"
                                              : param.param == SIGTERM ? "SIGTERM"
                                                                      : "SIGHUP");
                         });

}  // namespace
}  // namespace cramq::testing
