// #14 items 13 and 9 (output part): an episode name holding terminal escapes (ESC]0;..., ESC[2J) or
// invalid UTF-8 (a name cut mid-character) is shown escaped / with U+FFFD, never raw, through the
// real CLI; JSON output no longer fails on it.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/cli_runner.h"
#include "common/fixture_db.h"
#include "common/temp_dir.h"
#include "cramq/core/display_text.h"

namespace cramq::testing {
namespace {

const std::string kHostile = "ep\x1b]0;pwned\x07\x1b[2J-caf\xC3";  // a title change, a clear, a cut "é"

class DisplayText : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = dir_.file("episodes.db");
    FixtureDb db(db_);
    const std::int64_t e = db.episode(kHostile, 10 * kSec);
    const std::int64_t t = db.task(e, 0, "Grasp", 0, 0, 5 * kSec, "Failed");
    db.failure(e, t, "ManipulationFailed", 4 * kSec);
  }
  TempDir dir_;
  std::string db_;
};

TEST(DisplayTextFunction, EscapesControlsAndReplacesInvalidUtf8) {
  EXPECT_EQ(display_text(kHostile), "ep\\e]0;pwned\\x07\\e[2J-caf\xEF\xBF\xBD");
  EXPECT_EQ(display_text("a\tb\nc"), "a\\tb\\nc");
  EXPECT_EQ(display_text("a\tb\nc", Newlines::kKeep), "a\tb\nc");
  EXPECT_EQ(display_text("\xC2\x9B"
                         "31m"),
            "\\u{9B}31m");  // C1 CSI
  EXPECT_EQ(valid_utf8("caf\xC3\xA9"), "caf\xC3\xA9");
  EXPECT_EQ(valid_utf8("\xED\xA0\x80"), "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");  // a surrogate
  EXPECT_EQ(valid_utf8("\xC0\xAF"), "\xEF\xBF\xBD\xEF\xBF\xBD");                  // an overlong '/'
}

// #14 item 13
TEST_F(DisplayText, QueryTableShowsEscapesNotRawControls) {
  const ProcessResult r = run_cramq({"query", db_, "--no-lib", "-e", "?- Task(t)."});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ep\\e]0;pwned\\x07\\e[2J-caf\xEF\xBF\xBD"), std::string::npos) << r.out;
}

// #14 item 13
TEST_F(DisplayText, CheckFindingsShowEscapesNotRawControls) {
  const std::string rules = dir_.file("rules.dl");
  const ProcessResult written =
      run_shell("printf 'GraspError(t) :- TaskOutcome(t, Failed).\\n' > " + shell_quote(rules));
  ASSERT_EQ(written.exit_code, 0);
  const ProcessResult r = run_cramq({"check", db_, "--no-lib", "--rules", rules});
  EXPECT_EQ(r.exit_code, 1) << r.describe();
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ep\\e]0;pwned"), std::string::npos) << r.out;
}

// #14 item 9
TEST_F(DisplayText, QueryJsonAndCsvCarryValidUtf8) {
  const ProcessResult json = run_cramq({"query", db_, "--no-lib", "--format", "json", "-e", "?- Task(t)."});
  ASSERT_EQ(json.exit_code, 0) << json.describe();
  const auto doc = nlohmann::json::parse(json.out);
  EXPECT_EQ(doc["rows"][0]["episode"], "ep\x1b]0;pwned\x07\x1b[2J-caf\xEF\xBF\xBD");
  const ProcessResult csv = run_cramq({"query", db_, "--no-lib", "--format", "csv", "-e", "?- Task(t)."});
  ASSERT_EQ(csv.exit_code, 0) << csv.describe();
  EXPECT_EQ(valid_utf8(csv.out), csv.out);
  EXPECT_NE(csv.out.find("caf\xEF\xBF\xBD"), std::string::npos) << csv.out;
}

}  // namespace
}  // namespace cramq::testing
