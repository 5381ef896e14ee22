// Runs the built `cramq` (or any program) as a child process for the black-box tests of every
// component: standard output, standard error and the exit code captured separately, optional
// standard input, and a timeout after which the child and everything it started are killed.
// Included as "common/cli_runner.h"; linked into every test by cramq_add_test (tests/CMakeLists.txt).
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cramq::testing {

struct ProcessOptions {
  // Bytes written to the child's standard input, which is then closed; without it, /dev/null.
  std::optional<std::string> input;
  // The child's process group is killed with SIGKILL when it has not exited after this long.
  std::chrono::milliseconds timeout = std::chrono::minutes(2);
  // Extra environment entries, "NAME=VALUE", added to (or replacing in) the test's environment.
  std::vector<std::string> env;
};

struct ProcessResult {
  // The exit status; 128 + N when the child died of signal N (as a shell reports it); -1 when it
  // could not be started.
  int exit_code = -1;
  std::string out;
  std::string err;
  bool timed_out = false;
  // "exit 2 [timed out]\nstdout: ...\nstderr: ..." for assertion messages.
  std::string describe() const;
};

// Runs `argv[0]` (a path, not searched in PATH) with `argv`; no shell is involved.
ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options = {});

// Runs the built cramq (CRAMQ_CLI_PATH) with `args`, no shell.
ProcessResult run_cramq(const std::vector<std::string>& args, const ProcessOptions& options = {});

// Runs `cramq <args>` through /bin/sh: `args` is shell text (quoted as for sh, and may redirect or
// pipe), for the tests that need the shell; prefer run_cramq.
ProcessResult run_cramq_shell(const std::string& args, const ProcessOptions& options = {});

// Runs `command` with /bin/sh -c (for tools other than cramq: xmllint, swipl, scripts).
ProcessResult run_shell(const std::string& command, const ProcessOptions& options = {});

// `text` quoted for /bin/sh: 'text' with every ' written as '\''.
std::string shell_quote(std::string_view text);

// The path of the built cramq binary.
std::string cramq_path();

}  // namespace cramq::testing
