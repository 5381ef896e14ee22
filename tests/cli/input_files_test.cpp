// #14 item 14 (rule and CSV files) and item 20 (baseline): files a user names are read only when they
// are regular files of a sane size. /dev/zero, a FIFO or a directory is refused with one line naming
// it and exit 2, instead of a hang, a read until bad_alloc, or an empty baseline. Through the real CLI.
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "common/cli_runner.h"
#include "common/temp_dir.h"

namespace cramq::testing {
namespace {

const std::string kLog = std::string(CRAMQ_SOURCE_DIR) + "/sample_logs/set-table-recovered.cramlog";

class InputFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = dir_.file("episodes.db");
    const ProcessResult imported = run_cramq({"import", "-d", db_, kLog});
    ASSERT_EQ(imported.exit_code, 0) << imported.describe();
  }
  // cramq with its address space capped, so that a regression reading /dev/zero fails fast instead of
  // taking the machine's memory; and a short timeout, so that a regression blocking on a FIFO fails.
  ProcessResult capped(const std::vector<std::string>& args, const std::string& input = "") {
#if defined(__SANITIZE_ADDRESS__)
    // AddressSanitizer reserves terabytes of address space for its shadow memory: no cap under it.
    std::string line = "exec " + shell_quote(cramq_path());
#else
    std::string line = "ulimit -v 2000000; exec " + shell_quote(cramq_path());
#endif
    for (const std::string& a : args) line += " " + shell_quote(a);
    ProcessOptions options;
    options.timeout = std::chrono::seconds(30);
    if (!input.empty()) options.input = input;
    return run_shell(line, options);
  }
  TempDir dir_;
  std::string db_;
};

// #14 item 14
TEST_F(InputFiles, QueryFileThatIsACharacterDeviceIsRefused) {
  const ProcessResult r = capped({"query", db_, "--no-lib", "-f", "/dev/zero"});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_EQ(r.err, "cramq query: /dev/zero: query file is not a regular file (a character device)\n");
}

// #14 item 14
TEST_F(InputFiles, QueryFileThatIsAFifoIsRefusedWithoutWaitingForAWriter) {
  const std::string fifo = dir_.file("rules.dl");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const ProcessResult r = capped({"query", db_, "--no-lib", "-f", fifo});
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_NE(r.err.find(fifo + ": query file is not a regular file (a FIFO)"), std::string::npos) << r.err;
}

// #14 item 14
TEST_F(InputFiles, FactsFileThatIsACharacterDeviceIsRefused) {
  const ProcessResult r = capped({"query", db_, "--no-lib", "--facts", "R=/dev/zero", "-e", "?- R(x)."});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_NE(r.err.find("/dev/zero: facts file is not a regular file (a character device)"), std::string::npos)
      << r.err;
}

// #14 item 14
TEST_F(InputFiles, CheckRulesThatAreACharacterDeviceAreRefused) {
  const ProcessResult r = capped({"check", db_, "--no-lib", "--rules", "/dev/zero"});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_NE(r.err.find("/dev/zero: rule file is not a regular file (a character device)"), std::string::npos)
      << r.err;
}

// #14 item 14: the repl stays up and says why.
TEST_F(InputFiles, ReplLoadOfACharacterDeviceIsRefusedAndTheSessionGoesOn) {
  const ProcessResult r = capped({"repl", "--no-lib", db_}, ":load /dev/zero\n?- TopLevel(t).\n");
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_NE(r.err.find("/dev/zero: rule file is not a regular file (a character device)"), std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("set-table"), std::string::npos) << r.out;  // the top-level task, by its path
}

// #14 item 14: a regular file past the limit (sparse: it takes no disk).
TEST_F(InputFiles, QueryFileOverTheSizeLimitIsRefused) {
  const std::string big = dir_.file("big.dl");
  std::ofstream(big) << "?- Task(t).\n";
  std::filesystem::resize_file(big, (std::uintmax_t{64} << 20) + 1);
  const ProcessResult r = capped({"query", db_, "--no-lib", "-f", big});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_NE(r.err.find(big + ": query file is 67108865 bytes; the limit is 67108864 bytes"),
            std::string::npos)
      << r.err;
}

// #14 item 20
TEST_F(InputFiles, BaselineThatIsADirectoryIsBadInput) {
  const ProcessResult r = run_cramq({"check", db_, "--baseline", dir_.path().string()});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_NE(r.err.find(dir_.path().string() + ": baseline file is a directory"), std::string::npos) << r.err;
}

TEST_F(InputFiles, MissingBaselineIsStillBadInput) {
  const ProcessResult r = run_cramq({"check", db_, "--baseline", dir_.file("none.txt")});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_NE(r.err.find(dir_.file("none.txt") + ": no such file"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace cramq::testing
