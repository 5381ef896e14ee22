#include "cli.h"

#include <sstream>

#include <gtest/gtest.h>

#include "exit_codes.h"

namespace cramq::cli {
namespace {

TEST(Cli, VersionPrintsTheVersion) {
  std::ostringstream out, err;
  EXPECT_EQ(run_cli({"cramq", "--version"}, out, err), kExitOk);
  EXPECT_NE(out.str().find("cramq "), std::string::npos);
}

TEST(Cli, UnknownSubcommandIsBadInput) {
  std::ostringstream out, err;
  EXPECT_EQ(run_cli({"cramq", "no-such-command"}, out, err), kExitBadInput);
  EXPECT_NE(err.str().find("cramq:"), std::string::npos);
}

}  // namespace
}  // namespace cramq::cli
