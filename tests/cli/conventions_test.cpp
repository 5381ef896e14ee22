// #16 item 1: one set of command-line conventions (docs/cli.md) in every subcommand, through the real
// binary: the shared options in every --help, `cramq help`, `-` for standard input, formats from -o's
// extension, bulky output refused on a terminal, colour only on a terminal and never with NO_COLOR,
// the hidden old spellings.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/cli_runner.h"
#include "common/temp_dir.h"

namespace cramq::testing {
namespace {

namespace fs = std::filesystem;

const std::string kSamples = std::string(CRAMQ_SOURCE_DIR) + "/sample_logs/";
const std::string kClean = kSamples + "set-table-clean.cramlog";
const std::string kBug = kSamples + "set-table-bug.cramlog";

// The subcommands `cramq --help` lists: new commands are walked without editing this test.
std::vector<std::string> subcommands() {
  const ProcessResult help = run_cramq({"--help"});
  EXPECT_EQ(help.exit_code, 0) << help.describe();
  std::vector<std::string> names;
  std::istringstream lines(help.out.substr(help.out.find("Subcommands:")));
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    std::smatch m;
    if (std::regex_search(line, m, std::regex("^  ([a-z][a-z0-9-]*)\\s"))) names.push_back(m[1]);
  }
  return names;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `command` (shell text) with a pseudo-terminal as standard output (util-linux `script`), so
// that cramq sees a terminal.
ProcessResult on_terminal(const std::string& command) {
  return run_shell("script -qec " + shell_quote(cramq_path() + " " + command) + " /dev/null");
}

TEST(Conventions, EverySubcommandsHelpHasTheSharedOptions) {
  const std::vector<std::string> names = subcommands();
  ASSERT_GE(names.size(), 13u);
  // The commands that read or write a database, and those that print records (docs/cli.md).
  const std::set<std::string> with_db = {"import", "query", "repl",     "export",
                                         "check",  "diff",  "timeline", "stats"};
  const std::set<std::string> with_format = {"record", "info", "verify", "import", "query", "check", "diff"};
  const std::set<std::string> with_output_file = {"info", "verify", "query", "check", "diff"};
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const ProcessResult help = run_cramq({name, "--help"});
    ASSERT_EQ(help.exit_code, 0) << help.describe();
    EXPECT_NE(help.out.find("Usage: cramq " + name + " "), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("-q,--quiet"), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("-v,--verbose"), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("-h,--help"), std::string::npos) << help.out;
    // CLI11's decorations of flag defaults (`--no-poses{false}`) are not for readers.
    EXPECT_FALSE(std::regex_search(help.out, std::regex("--[a-z-]+\\{"))) << help.out;
    EXPECT_EQ(help.out.find("--database"), std::string::npos) << "the old spelling is hidden: " << help.out;
    EXPECT_EQ(help.out.find("-d,--db") != std::string::npos, with_db.count(name) > 0) << help.out;
    EXPECT_EQ(help.out.find("--format") != std::string::npos, with_format.count(name) > 0) << help.out;
    if (with_output_file.count(name) > 0) {
      EXPECT_NE(help.out.find("-o,--output"), std::string::npos) << help.out;
    }
    // `cramq help NAME` is the same text.
    const ProcessResult via_help = run_cramq({"help", name});
    EXPECT_EQ(via_help.exit_code, 0) << via_help.describe();
    EXPECT_EQ(via_help.out, help.out);
  }
}

TEST(Conventions, HelpCommandExitsZeroAndNamesUnknownCommands) {
  const ProcessResult help = run_cramq({"help"});
  EXPECT_EQ(help.exit_code, 0) << help.describe();
  EXPECT_NE(help.out.find("Usage: cramq [OPTIONS] [SUBCOMMAND]"), std::string::npos) << help.out;
  const ProcessResult unknown = run_cramq({"help", "frobnicate"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_EQ(unknown.err, "cramq help: no command `frobnicate` (cramq help lists them)\n");
}

TEST(Conventions, DashReadsALogFromStandardInput) {
  ProcessOptions stdin_log;
  stdin_log.input = slurp(kClean);
  const ProcessResult info = run_cramq({"info", "--format", "json", "-"}, stdin_log);
  ASSERT_EQ(info.exit_code, 0) << info.describe();
  const auto json = nlohmann::json::parse(info.out);
  ASSERT_EQ(json.size(), 1u);
  EXPECT_EQ(json[0]["file"], "-");
  EXPECT_EQ(json[0]["name"], "set-table-1");
  const ProcessResult from_file = run_cramq({"dump", kClean});
  const ProcessResult dumped = run_cramq({"dump", "-"}, stdin_log);
  ASSERT_EQ(dumped.exit_code, 0) << dumped.describe();
  EXPECT_EQ(dumped.out, from_file.out);
  const std::string verified = run_cramq({"verify", kClean}).out;
  EXPECT_EQ(run_cramq({"verify", "-"}, stdin_log).out, "-" + verified.substr(kClean.size()));
  EXPECT_NE(verified.find(": intact ("), std::string::npos) << verified;

  // convert - OUT: JSON Lines on standard input; the log it writes dumps back to the same lines.
  TempDir dir;
  ProcessOptions jsonl;
  jsonl.input = from_file.out;
  const ProcessResult converted = run_cramq({"convert", "-", dir.file("copy.cramlog")}, jsonl);
  ASSERT_EQ(converted.exit_code, 0) << converted.describe();
  EXPECT_EQ(run_cramq({"dump", dir.file("copy.cramlog")}).out, from_file.out);
  // ... and convert IN - writes the log to standard output (a pipe here).
  const ProcessResult piped =
      run_cramq_shell("convert " + shell_quote(dir.file("copy.cramlog")) + " - < /dev/null");
  EXPECT_EQ(piped.exit_code, 2) << "a log is not JSON Lines: " << piped.describe();
  const ProcessResult to_stdout =
      run_cramq_shell("convert - - > " + shell_quote(dir.file("piped.cramlog")), jsonl);
  ASSERT_EQ(to_stdout.exit_code, 0) << to_stdout.describe();
  EXPECT_EQ(run_cramq({"dump", dir.file("piped.cramlog")}).out, from_file.out);
}

TEST(Conventions, InfoTakesManyLogsAndSaysWhatANonLogIs) {
  std::vector<std::string> args = {"info", "--format", "jsonl"};
  for (const auto& entry : fs::directory_iterator(kSamples)) {
    if (entry.path().extension() == ".cramlog") args.push_back(entry.path().string());
  }
  const ProcessResult many = run_cramq(args);
  ASSERT_EQ(many.exit_code, 0) << many.describe();
  EXPECT_EQ(static_cast<std::size_t>(std::count(many.out.begin(), many.out.end(), '\n')), args.size() - 3);

  TempDir dir;
  const std::string db = dir.file("episodes.db");
  ASSERT_EQ(run_cramq({"import", kClean, "-d", db}).exit_code, 0);
  const ProcessResult on_db = run_cramq({"info", db});
  EXPECT_EQ(on_db.exit_code, 2);
  EXPECT_EQ(on_db.err,
            "cramq info: " + db +
                ": an SQLite database, not an episode log (cramq query, check, export read databases)\n");
}

TEST(Conventions, OutputFormatComesFromTheExtensionAndAnUnknownOneIsAnError) {
  TempDir dir;
  const std::string db = dir.file("episodes.db");
  ASSERT_EQ(run_cramq({"import", kClean, kBug, "-d", db}).exit_code, 0);
  const std::string query = "?- TaskName(t, n), TopLevel(t).";
  ASSERT_EQ(run_cramq({"query", "-d", db, "-e", query, "-o", dir.file("answers.csv")}).exit_code, 0);
  EXPECT_EQ(slurp(dir.file("answers.csv")).substr(0, 12), "episode,t,n\n");
  ASSERT_EQ(run_cramq({"query", "-d", db, "-e", query, "-o", dir.file("answers.json")}).exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir.file("answers.json")))["rows"].size(), 2u);
  // --format wins over the extension.
  ASSERT_EQ(
      run_cramq({"query", "-d", db, "-e", query, "--format", "jsonl", "-o", dir.file("a.json")}).exit_code,
      0);
  const std::string lines = slurp(dir.file("a.json"));
  EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 2);
  const ProcessResult unknown = run_cramq({"query", "-d", db, "-e", query, "-o", dir.file("answers.yaml")});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("answers.yaml: unknown extension `.yaml`"), std::string::npos) << unknown.err;
  EXPECT_FALSE(fs::exists(dir.file("answers.yaml")));
  // The same convention in another command.
  ASSERT_EQ(run_cramq({"verify", kClean, kBug, "-o", dir.file("verify.csv")}).exit_code, 0);
  EXPECT_EQ(slurp(dir.file("verify.csv")).substr(0, 22), "file,integrity,events,");
  EXPECT_EQ(run_cramq({"check", db, "-o", dir.file("check.xml")}).exit_code, 2);
}

TEST(Conventions, BulkyOutputIsRefusedOnATerminalUnlessDashO) {
  if (run_shell("script -qec true /dev/null").exit_code != 0) GTEST_SKIP() << "util-linux script is missing";
  TempDir dir;
  const std::string db = dir.file("episodes.db");
  ASSERT_EQ(run_cramq({"import", kClean, "-d", db}).exit_code, 0);
  const ProcessResult svg = on_terminal("timeline set-table-1 -d " + shell_quote(db));
  EXPECT_EQ(svg.exit_code, 2) << svg.describe();
  EXPECT_NE(
      svg.out.find("refusing to write SVG to a terminal; give -o FILE, or -o - to write it here anyway"),
      std::string::npos)
      << svg.describe();
  const ProcessResult forced = on_terminal("timeline set-table-1 -d " + shell_quote(db) + " -o -");
  EXPECT_EQ(forced.exit_code, 0) << forced.describe();
  EXPECT_NE(forced.out.find("<svg"), std::string::npos);
  const ProcessResult prolog = on_terminal("export -d " + shell_quote(db));
  EXPECT_EQ(prolog.exit_code, 2) << prolog.describe();
  EXPECT_NE(prolog.out.find("refusing to write Prolog facts to a terminal"), std::string::npos);
  // A pipe is not a terminal: both write.
  EXPECT_NE(run_cramq({"timeline", "set-table-1", "-d", db}).out.find("<svg"), std::string::npos);
  EXPECT_NE(run_cramq({"export", db}).out.find("task("), std::string::npos);
  // A picture is .svg or .html: x.png is an error, and nothing is written.
  const ProcessResult png = run_cramq({"timeline", "set-table-1", "-d", db, "-o", dir.file("x.png")});
  EXPECT_EQ(png.exit_code, 2);
  EXPECT_NE(png.err.find("x.png: unknown extension `.png`"), std::string::npos) << png.err;
  EXPECT_FALSE(fs::exists(dir.file("x.png")));
}

TEST(Conventions, ColourOnlyOnATerminalAndNeverWithNoColor) {
  const std::vector<std::string> diff = {"diff", kClean, kBug};
  EXPECT_EQ(run_cramq(diff).out.find("\x1b["), std::string::npos) << "piped: no colour";
  ProcessOptions force;
  force.env = {"CLICOLOR_FORCE=1"};
  EXPECT_NE(run_cramq(diff, force).out.find("\x1b[32madded\x1b[0m"), std::string::npos);
  ProcessOptions no_color;
  no_color.env = {"CLICOLOR_FORCE=1", "NO_COLOR=1"};
  EXPECT_EQ(run_cramq(diff, no_color).out.find("\x1b["), std::string::npos);
  if (run_shell("script -qec true /dev/null").exit_code == 0) {
    const std::string command = "diff " + shell_quote(kClean) + " " + shell_quote(kBug);
    EXPECT_NE(on_terminal(command).out.find("\x1b[32madded"), std::string::npos);
    const ProcessResult plain =
        run_shell("NO_COLOR=1 script -qec " + shell_quote(cramq_path() + " " + command) + " /dev/null");
    EXPECT_EQ(plain.out.find("\x1b["), std::string::npos) << plain.out;
  }
  // Diagnostics: the severity word.
  const ProcessResult bad = run_cramq({"query", kClean, "-e", "?- NoSuch(x)."}, force);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("\x1b[31merror[E"), std::string::npos) << bad.err;
}

TEST(Conventions, TheDatabaseIsDashDEverywhereAndTheOldSpellingStillWorks) {
  TempDir dir;
  const std::string db = dir.file("old.db");
  ASSERT_EQ(run_cramq({"import", kClean, "--database", db}).exit_code, 0) << "hidden alias";
  const std::string query = "?- TopLevel(t).";
  const ProcessResult positional = run_cramq({"query", db, "-e", query, "--format", "csv"});
  const ProcessResult dash_d = run_cramq({"query", "-d", db, "-e", query, "--format", "csv"});
  const ProcessResult long_form = run_cramq({"query", "--db", db, "-e", query, "--format", "csv"});
  ASSERT_EQ(dash_d.exit_code, 0) << dash_d.describe();
  EXPECT_EQ(dash_d.out, positional.out);
  EXPECT_EQ(long_form.out, positional.out);
  EXPECT_EQ(run_cramq({"check", "-d", db, "-q"}).exit_code, 0);
  EXPECT_EQ(run_cramq({"export", "-d", db, "-o", dir.file("facts.pl")}).exit_code, 0);
  EXPECT_TRUE(fs::exists(dir.file("facts.pl")));
}

TEST(Conventions, QuietAndVerbose) {
  // verify -q: nothing for intact logs; diff -q: nothing, the exit status says it.
  EXPECT_EQ(run_cramq({"verify", "-q", kClean}).out, "");
  const ProcessResult diff = run_cramq({"diff", "-q", kClean, kBug});
  EXPECT_EQ(diff.exit_code, 1);
  EXPECT_EQ(diff.out, "");
  // record -v: a line per episode as well as the summary; -q: none.
  TempDir dir;
  const ProcessResult verbose =
      run_cramq({"record", "--scenario", "fetch-cup", "--episodes", "2", "-o", dir.file("runs"), "-v"});
  ASSERT_EQ(verbose.exit_code, 0) << verbose.describe();
  EXPECT_EQ(std::count(verbose.out.begin(), verbose.out.end(), '\n'), 3) << verbose.out;
  const ProcessResult quiet =
      run_cramq({"record", "--scenario", "fetch-cup", "--episodes", "2", "-o", dir.file("runs2"), "-q"});
  EXPECT_EQ(quiet.exit_code, 0);
  EXPECT_EQ(quiet.out, "");
  const ProcessResult records = run_cramq({"record", "--scenario", "fetch-cup", "--seed", "7", "-o",
                                           dir.file("one.cramlog"), "--format", "json"});
  ASSERT_EQ(records.exit_code, 0) << records.describe();
  const auto json = nlohmann::json::parse(records.out);
  EXPECT_EQ(json[0]["name"], "fetch-cup-7");
  EXPECT_TRUE(json[0]["duration_ns"].is_number_integer());
}

}  // namespace
}  // namespace cramq::testing
