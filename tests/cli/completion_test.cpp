// #16 item 5: shell completion and man pages, generated from the CLI11 definitions. The bash script is
// sourced in a real bash and driven through COMP_WORDS/COMP_CWORD as bash's completion does; the man
// pages are rendered with `man -l`.
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/cli_runner.h"
#include "common/temp_dir.h"

namespace cramq::testing {
namespace {

class Completion : public ::testing::Test {
 protected:
  void SetUp() override {
    script_ = dir_.file("cramq.bash");
    const ProcessResult written = run_cramq({"completion", "bash", "-o", script_});
    ASSERT_EQ(written.exit_code, 0) << written.describe();
  }
  // What bash offers for the words typed so far (the last one is being completed).
  std::set<std::string> complete(const std::vector<std::string>& words) {
    std::string array;
    for (const std::string& w : words) array += " " + shell_quote(w);
    const std::string program = "source " + shell_quote(script_) + "; COMP_WORDS=(" + array +
                                "); COMP_CWORD=" + std::to_string(words.size() - 1) +
                                "; _cramq; printf '%s\\n' \"${COMPREPLY[@]}\"";
    const ProcessResult r = run_process({"/bin/bash", "-c", program});
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    std::set<std::string> offered;
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);)
      if (!line.empty()) offered.insert(line);
    return offered;
  }
  TempDir dir_;
  std::string script_;
};

TEST_F(Completion, BashCompletesCommandsOptionsAndValues) {
  EXPECT_EQ(complete({"cramq", "qu"}), std::set<std::string>{"query"});
  EXPECT_EQ(complete({"cramq", "com"}), std::set<std::string>{"completion"});
  EXPECT_EQ(complete({"cramq", "query", "--fo"}), std::set<std::string>{"--format"});
  EXPECT_EQ(complete({"cramq", "query", "--format", "j"}), (std::set<std::string>{"json", "jsonl"}));
  EXPECT_EQ(complete({"cramq", "record", "--scenario", ""}),
            (std::set<std::string>{"set-table", "clean-table", "fetch-cup"}));
  EXPECT_EQ(complete({"cramq", "help", "ti"}), std::set<std::string>{"timeline"});
  EXPECT_EQ(complete({"cramq", "completion", ""}), (std::set<std::string>{"bash", "zsh", "fish"}));
  // A file argument completes file names.
  EXPECT_EQ(complete({"cramq", "info", std::string(CRAMQ_SOURCE_DIR) + "/sample_logs/clean-t"}),
            std::set<std::string>{std::string(CRAMQ_SOURCE_DIR) + "/sample_logs/clean-table.cramlog"});
  const ProcessResult registered =
      run_process({"/bin/bash", "-c", "source " + shell_quote(script_) + "; complete -p cramq"});
  EXPECT_NE(registered.out.find("-F _cramq cramq"), std::string::npos) << registered.describe();
}

// The completion offers exactly the options each command's --help lists (hidden old spellings not).
TEST_F(Completion, BashOffersEveryOptionOfEveryCommandsHelp) {
  const ProcessResult help = run_cramq({"--help"});
  std::istringstream lines(help.out.substr(help.out.find("Subcommands:")));
  std::string line;
  std::getline(lines, line);
  int commands = 0;
  while (std::getline(lines, line)) {
    std::smatch m;
    if (!std::regex_search(line, m, std::regex("^  ([a-z][a-z0-9-]*)\\s"))) continue;
    const std::string name = m[1];
    SCOPED_TRACE(name);
    ++commands;
    const std::string text = run_cramq({name, "--help"}).out;
    std::set<std::string> listed;
    // Each option line: `  -d,--db TEXT   description`; the names are the first word.
    std::istringstream option_lines(text.substr(text.find("Options:")));
    for (std::string option_line; std::getline(option_lines, option_line);) {
      if (option_line.rfind("  -", 0) != 0) continue;
      std::istringstream names(option_line.substr(2, option_line.find(' ', 2) - 2));
      for (std::string option; std::getline(names, option, ',');) listed.insert(option);
    }
    std::set<std::string> offered = complete({"cramq", name, "-"});
    EXPECT_EQ(offered, listed);
  }
  EXPECT_GE(commands, 14);
}

TEST(CompletionScripts, ZshAndFishNameEveryCommandAndOption) {
  const ProcessResult zsh = run_cramq({"completion", "zsh"});
  ASSERT_EQ(zsh.exit_code, 0);
  EXPECT_EQ(zsh.out.rfind("#compdef cramq\n", 0), 0u);
  EXPECT_NE(
      zsh.out.find("'--format[table, csv, json or jsonl (default\\: from -o'\\''s extension, else table)]"
                   ":FORMAT:(table csv json jsonl)'"),
      std::string::npos)
      << zsh.out.substr(0, 2000);
  const ProcessResult fish = run_cramq({"completion", "fish"});
  ASSERT_EQ(fish.exit_code, 0);
  EXPECT_NE(fish.out.find("complete -c cramq -n '__fish_seen_subcommand_from import' -s d -l db -r -F"),
            std::string::npos)
      << fish.out.substr(0, 2000);
  // When the shells are installed, they parse what was generated.
  for (const std::string& shell : {std::string("zsh"), std::string("fish")}) {
    if (run_shell("command -v " + shell + " >/dev/null").exit_code != 0) continue;
    TempDir dir;
    const std::string file = dir.file("script");
    ASSERT_EQ(run_cramq({"completion", shell, "-o", file}).exit_code, 0);
    EXPECT_EQ(run_shell(shell + " -n " + shell_quote(file)).exit_code, 0) << shell;
  }
  const ProcessResult unknown = run_cramq({"completion", "tcsh"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_EQ(unknown.err, "cramq completion: unknown shell `tcsh` (bash, zsh, fish)\n");
}

// man's bold and underline are overstrikes (`c\bc`, `_\bc`): the text without them.
const std::string kPlain = "sed -e 's/.\x08//g'";

TEST(ManPages, RenderWithManAndListEveryOption) {
  if (run_shell("command -v man >/dev/null").exit_code != 0) GTEST_SKIP() << "man is not installed";
  TempDir dir;
  ASSERT_EQ(run_cramq({"man", "-o", dir.path().string()}).exit_code, 0);
  const ProcessResult page =
      run_shell("MANWIDTH=200 man -P cat -l " + shell_quote(dir.file("cramq-query.1")) + " 2>&1 | " + kPlain);
  ASSERT_EQ(page.exit_code, 0) << page.describe();
  for (const char* section : {"NAME", "SYNOPSIS", "DESCRIPTION", "OPTIONS", "EXIT STATUS", "ENVIRONMENT"}) {
    EXPECT_NE(page.out.find(section), std::string::npos) << section << "\n" << page.out;
  }
  EXPECT_NE(page.out.find("cramq-query - Answer a Datalog query"), std::string::npos) << page.out;
  EXPECT_NE(page.out.find("cramq query [OPTIONS]"), std::string::npos) << page.out;
  EXPECT_NE(page.out.find("-d, --db TEXT"), std::string::npos) << page.out;
  EXPECT_NE(page.out.find("One of: table, csv, json, jsonl."), std::string::npos) << page.out;
  const ProcessResult main_page =
      run_shell("MANWIDTH=200 man -P cat -l " + shell_quote(dir.file("cramq.1")) + " 2>&1 | " + kPlain);
  ASSERT_EQ(main_page.exit_code, 0);
  EXPECT_NE(main_page.out.find("cramq-timeline(1)"), std::string::npos) << main_page.out;
  // man reports roff errors on standard error: none.
  const ProcessResult warnings =
      run_shell("man --warnings -P cat -l " + shell_quote(dir.file("cramq-query.1")) + " 2>&1 >/dev/null");
  EXPECT_EQ(warnings.out, "") << warnings.out;
  // The build wrote them too, for cmake --install.
  EXPECT_TRUE(std::filesystem::exists(std::string(CRAMQ_BINARY_DIR) + "/man/cramq-import.1"));
}

}  // namespace
}  // namespace cramq::testing
