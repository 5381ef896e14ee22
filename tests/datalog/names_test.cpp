// The names a log is written in can be asked about (#15): quoted atoms, printed values that paste back
// into a query, the warning for a constant no episode holds, every example of the documentation on
// what `cramq record` writes; and the parser's depth limit (#14 item 2). Black box, through the built
// binary, on episodes recorded by `cramq record` in each test.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli_runner.h"
#include "common/temp_dir.h"

namespace cramq::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

struct Output {
  int code = 0;
  std::string out;  // stdout
  std::string err;  // stderr
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

class Recorded : public ::testing::Test {
 protected:
  Output cramq(const std::vector<std::string>& args, const std::string& input = "") {
    ProcessOptions options;
    if (!input.empty()) options.input = input;
    ProcessResult p = run_cramq(args, options);
    return Output{p.exit_code, p.out, p.err};
  }
  // Two set-table episodes and one with the same-object-twice bug, imported into one database.
  void record() {
    const std::string logs = dir_.file("logs");
    ASSERT_EQ(cramq({"record", "--scenario", "set-table", "--seed", "1", "--episodes", "2", "--pose-rate",
                     "10", "-o", logs})
                  .code,
              0);
    ASSERT_EQ(cramq({"record", "--scenario", "set-table", "--seed", "11", "--bug", "same-object-twice",
                     "--pose-rate", "10", "-o", logs + "/bug.cramlog"})
                  .code,
              0);
    // docs/stdlib.md's blind grasp: set-table-1 without Plate1's perception, as a second episode.
    Output dumped = cramq({"dump", logs + "/set-table-1.cramlog"});
    ASSERT_EQ(dumped.code, 0) << dumped.err;
    std::istringstream lines(dumped.out);
    std::string line, blind;
    while (std::getline(lines, line)) {
      if (line.find("\"ObjectPerceived\",\"args\":[\"Plate1\"") != std::string::npos) continue;
      if (blind.empty()) {
        line = std::regex_replace(line, std::regex("\"uuid\":\"[^\"]*\""),
                                  "\"uuid\":\"6d1f0c9e-0000-4000-8000-00000000b11d\"");
        line = std::regex_replace(line, std::regex("\"name\":\"set-table-1\""), "\"name\":\"blind\"");
      }
      blind += line + "\n";
    }
    write(dir_.file("blind.jsonl"), blind);
    ASSERT_EQ(cramq({"convert", dir_.file("blind.jsonl"), logs + "/blind.cramlog"}).code, 0);
    Output imported = cramq({"import", logs, "-d", db()});
    ASSERT_EQ(imported.code, 0) << imported.err;
  }
  std::string db() const { return dir_.file("episodes.db"); }
  TempDir dir_{"cramq-names"};
};

TEST_F(Recorded, QuotedAtomsAskForTheRecordersNames) {
  record();
  Output r = cramq(
      {"query", db(), "--format", "csv", "-e", "?- TaskName(t, 'navigate'), Subtask(p, t), TaskGoal(p, g)."});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Achieve(Loc(Robot,"));
  EXPECT_EQ(r.err, "");
  // The name prints quoted, and the printed text pastes back into a query.
  r = cramq(
      {"query", db(), "--format", "csv", "-e", "?- TaskName(t, n), TaskGoal(t, Achieve(Loc(Robot, _)))."});
  EXPECT_THAT(r.out, HasSubstr(",'achieve'\n"));
  r = cramq({"query", db(), "--format", "csv", "-e", "?- FluentValueAt('gripper-state', v, 1s)."});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr(",Open\n"));
}

TEST_F(Recorded, QuotedAtomsEscapesAndStrings) {
  record();
  // `'Cup1'` is `Cup1`; `"Cup1"` is a string, never the atom; escapes read back as printed.
  Output r = cramq({"query", db(), "--format", "csv", "--no-warn-unknown", "-e",
                    "Name('Cup #1'). Name('it''s'). Name('back\\\\slash'). Name('Cup1'). Name(\"Cup1\"). "
                    "?- Name(x), x = Cup1."});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "episode,x\n-,Cup1\n");
  r = cramq({"query", db(), "--format", "csv", "--print", "Name", "-e",
             "Name('Cup #1'). Name('it''s'). Name('back\\\\slash'). Name('Cup1'). Name(\"Cup1\")."});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("-,'Cup #1'\n"));
  EXPECT_THAT(r.out, HasSubstr("-,'it\\'s'\n"));
  EXPECT_THAT(r.out, HasSubstr("-,'back\\\\slash'\n"));
  EXPECT_THAT(r.out, HasSubstr("-,\"\"\"Cup1\"\"\"\n"));  // the string, CSV-quoted
  // Each printed value is a constant that matches itself.
  for (const char* printed : {"'Cup #1'", "'it\\'s'", "'back\\\\slash'", "Cup1"}) {
    Output back = cramq({"query", db(), "--format", "csv", "-e",
                         "Name('Cup #1'). Name('it''s'). Name('back\\\\slash'). Name('Cup1'). ?- Name(" +
                             std::string(printed) + ")."});
    EXPECT_EQ(back.code, 0) << printed << ": " << back.err;
    EXPECT_EQ(back.out, "episode\n-\n") << printed;
  }
  r = cramq({"query", db(), "-e", "?- TaskName(t, 'navigate)."});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("<query>:1:16: error[E003]: unterminated quoted atom"));
}

TEST_F(Recorded, AConstantNoEpisodeHoldsIsWarnedWithTheDatabasesSpelling) {
  record();
  Output r = cramq({"query", db(), "-e", "?- TaskName(t, Navigate)."});
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.err,
              HasSubstr("<query>:1:16: warning[W002]: `Navigate` occurs in no episode of the database"));
  EXPECT_THAT(r.err, HasSubstr("did you mean `'navigate'`?"));
  EXPECT_THAT(r.out, HasSubstr("(0 rows)"));
  // `-`/`_` and quote-insensitive; a compound's functor with its arity; a string spelled like an atom.
  r = cramq({"query", db(), "-e", "?- FluentValueAt(GripperState, v, 1s)."});
  EXPECT_THAT(r.err, HasSubstr("did you mean `'gripper-state'`?"));
  r = cramq({"query", db(), "-e", "?- TaskGoal(t, Achive(g))."});
  EXPECT_THAT(r.err, HasSubstr("no episode holds a term `Achive(...)` with 1 argument"));
  EXPECT_THAT(r.err, HasSubstr("did you mean `Achieve`?"));
  r = cramq({"query", db(), "-e", "?- TaskName(t, \"navigate\")."});
  EXPECT_THAT(r.err, HasSubstr("the string \"navigate\" occurs in no episode"));
  EXPECT_THAT(r.err, HasSubstr("did you mean the atom `'navigate'`?"));
  // Silenced by the flag, by a fact of the program, and never for what the database holds.
  r = cramq({"query", db(), "--no-warn-unknown", "-e", "?- TaskName(t, Navigate)."});
  EXPECT_EQ(r.err, "");
  r = cramq({"query", db(), "-e", "Kind(Navigate). ?- Kind(k), TaskName(t, k)."});
  EXPECT_EQ(r.err, "");
  r = cramq({"query", db(), "-e", "?- TaskName(t, 'navigate'), TaskGoal(t, Achieve(Loc(Robot, p)))."});
  EXPECT_EQ(r.err, "");
  // In a rule file, at the constant's line and column.
  write(dir_.file("q.dl"), "% rules\nSlow(t) :- TaskName(t, Grasp),\n  TaskOutcome(t, Done).\n?- Slow(t).\n");
  r = cramq({"query", db(), "-f", dir_.file("q.dl")});
  EXPECT_THAT(r.err, HasSubstr("q.dl:2:24: warning[W002]: `Grasp` occurs in no episode"));
  EXPECT_THAT(r.err, HasSubstr("did you mean `'grasp'`?"));
}

// #14 item 2: a term pattern or parenthesised expression ~10,000 deep overflowed the parser's stack.
TEST_F(Recorded, DeepNestingIsADiagnosticNotACrash) {
  record();
  std::string deep_term = "?- TaskGoal(t, ";
  for (int i = 0; i < 10000; ++i) deep_term += "F(";
  deep_term += "x";
  for (int i = 0; i < 10000; ++i) deep_term += ")";
  deep_term += ").";
  std::string deep_parens = "?- TaskStart(t, s), s > ";
  for (int i = 0; i < 10000; ++i) deep_parens += "(";
  deep_parens += "1";
  for (int i = 0; i < 10000; ++i) deep_parens += ")";
  deep_parens += ".";
  Output r = cramq({"query", db(), "-e", deep_term});
  EXPECT_EQ(r.code, 2);
  // 300 levels are allowed: the 301st `F(` inside TaskGoal's argument, at column 16 + 2 * 300, is one too
  // many.
  EXPECT_THAT(r.err, HasSubstr("<query>:1:616: error[E013]: nested too deeply"));
  r = cramq({"query", db(), "-e", deep_parens});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("error[E013]: nested too deeply"));
  write(dir_.file("deep.dl"), "% deep\n" + deep_term + "\n");
  r = cramq({"query", db(), "-f", dir_.file("deep.dl")});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("deep.dl:2:616: error[E013]: nested too deeply"));
  r = cramq({"repl", db()}, deep_parens + "\n");
  EXPECT_THAT(r.out + r.err, HasSubstr("error[E013]: nested too deeply"));
  write(dir_.file("rules.dl"), "DeepError(t) :- TaskStart(t, s), s > " + deep_parens.substr(24) + "\n");
  r = cramq({"check", db(), "--rules", dir_.file("rules.dl")});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("rules.dl:1:"));
  EXPECT_THAT(r.err, HasSubstr("error[E013]: nested too deeply"));
  // A pattern as deep as a log's terms may be still parses.
  std::string ok = "?- TaskGoal(t, ";
  for (int i = 0; i < 256; ++i) ok += "F(";
  ok += "x";
  for (int i = 0; i < 256; ++i) ok += ")";
  ok += ").";
  r = cramq({"query", db(), "--no-warn-unknown", "--sql", "-e", ok});
  EXPECT_THAT(r.err, Not(HasSubstr("E013")));
}

TEST_F(Recorded, QueriesTheWayPeopleTypeThem) {
  record();
  // The final `.` may be left out.
  Output r = cramq({"query", db(), "--format", "csv", "-e", "UnachievedGoalError"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Achieve(ObjectPlacedAt(Cup1, Table))"));
  r = cramq({"query", db(), "--format", "csv", "-e", "?- TaskName(t, 'navigate'), TaskOutcome(t, Failed)"});
  EXPECT_EQ(r.code, 0) << r.err;
  // A mistyped predicate as the whole query gets a did-you-mean, with its location.
  r = cramq({"query", db(), "-e", "FailureCont."});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("<query>:1:1: error[E030]: unknown predicate `FailureCont`"));
  EXPECT_THAT(r.err, HasSubstr("did you mean `FailureCount`?"));
  r = cramq({"query", db(), "-e", "?- FailureCont(c, n)."});
  EXPECT_THAT(r.err, HasSubstr("did you mean `FailureCount`?"));
  // No diagnostic without a place.
  r = cramq({"query", db(), "-e", "Mine(t) :- Task(t)."});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("<query>:1:1: error[E023]: nothing to answer"));
  EXPECT_THAT(r.err, Not(HasSubstr("<builtin>")));
  // -L adds to the library path, in order; --no-lib removes only the standard library.
  std::filesystem::create_directories(dir_.file("a"));
  std::filesystem::create_directories(dir_.file("b"));
  write(dir_.file("a/mine.dl"), "include \"shared\".\nMine(o) :- UnachievedGoalError(o), Shared(o).\n");
  write(dir_.file("b/shared.dl"), "Shared(o) :- TaskGoal(t, o).\n");
  r = cramq({"query", db(), "--format", "csv", "-L", dir_.file("a"), "-L", dir_.file("b"), "-e", "Mine"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Achieve(ObjectPlacedAt(Cup1, Table))"));
  r = cramq({"query", db(), "--format", "csv", "--no-lib", "-L", dir_.file("b"), "-e", "Shared"});
  EXPECT_EQ(r.code, 0) << r.err;
  r = cramq({"query", db(), "--no-lib", "-L", dir_.file("b"), "-e", "UnachievedGoalError"});
  EXPECT_EQ(r.code, 2);
}

// #14 item 7: a task that ends before it begins was stored with inverted status intervals, so
// `Holds(TaskStatus(t, Created), ...)` was true after its end.
TEST_F(Recorded, ATaskEndingBeforeItBeginsIsClampedWithAWarning) {
  write(dir_.file("e.jsonl"),
        "{\"type\":\"header\",\"format\":\"1.0\",\"uuid\":\"0b7c1d52-3d6e-4d3a-9f57-1a2b3c4d5e6f\","
        "\"wall_clock_start_ns\":0,\"metadata\":{\"name\":\"backwards\"}}\n"
        "{\"type\":\"task_begin\",\"t\":3000,\"task\":1,\"parent\":0,\"name\":\"grasp\",\"goal\":null}\n"
        "{\"type\":\"task_status\",\"t\":5000,\"task\":1,\"status\":\"Active\"}\n"
        "{\"type\":\"task_end\",\"t\":1000,\"task\":1,\"outcome\":\"Done\",\"result\":null}\n");
  Output r = cramq({"convert", dir_.file("e.jsonl"), dir_.file("e.cramlog")});
  ASSERT_EQ(r.code, 0) << r.err;
  r = cramq({"import", dir_.file("e.cramlog"), "-d", db()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("1 task ends before their begin clamped to the begin (first: task 1 ends at "
                               "1000 ns, began at 3000 ns)"));
  EXPECT_THAT(r.err, HasSubstr("1 task status changes outside their task clamped into it"));
  r = cramq(
      {"query", db(), "--format", "csv", "-e", "?- TaskStart(t, s), TaskEnd(t, e), s = e, s > 2000ns."});
  EXPECT_THAT(r.out, HasSubstr("backwards,"));
  for (const char* status : {"Created", "Active"}) {
    for (const char* at : {"2000ns", "3000ns", "4000ns", "6000ns"}) {
      r = cramq({"query", db(), "--format", "csv", "-e",
                 std::string("?- Task(t), Holds(TaskStatus(t, ") + status + "), " + at + ")."});
      EXPECT_EQ(r.out, "episode,t\n") << status << " holds at " << at;
    }
  }
  r = cramq({"query", db(), "--format", "csv", "-e", "?- Task(t), Holds(TaskStatus(t, Done), 4000ns)."});
  EXPECT_THAT(r.out, HasSubstr("backwards,"));
}

// The ```datalog blocks of docs/query-language.md, and the `-e '...'` queries of the README, docs/ and
// docs/stdlib.md, run on what `cramq record` writes (not on a fixture spelled to suit them).
std::vector<std::pair<std::string, std::string>> documented_queries() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const char* doc : {"docs/query-language.md", "docs/stdlib.md", "docs/reports.md", "README.md"}) {
    std::istringstream in(slurp(std::string(CRAMQ_SOURCE_DIR) + "/" + doc));
    std::string line, block;
    int line_no = 0, start = 0;
    bool inside = false;
    const std::regex inline_query(R"re(cramq query \S+ (?:[^'"]*?)-e (?:'([^']*)'|"([^"]*)"))re");
    while (std::getline(in, line)) {
      ++line_no;
      if (!inside && line == "```datalog") {
        inside = true;
        start = line_no;
        block.clear();
      } else if (inside && line == "```") {
        inside = false;
        out.emplace_back(std::string(doc) + ":" + std::to_string(start), block);
      } else if (inside) {
        block += line + "\n";
      } else {
        std::smatch m;
        // --sql prints SQL, and --memory-limit shows a program stopped at its ceiling: not answers.
        if (std::regex_search(line, m, inline_query) && line.find("--sql") == std::string::npos &&
            line.find("--memory-limit") == std::string::npos)
          out.emplace_back(std::string(doc) + ":" + std::to_string(line_no),
                           m[1].matched ? m[1].str() : m[2].str());
      }
    }
  }
  return out;
}

TEST_F(Recorded, EveryDocumentedExampleAnswersOnRecordedEpisodes) {
  record();
  auto queries = documented_queries();
  ASSERT_GE(queries.size(), 25u);
  for (const auto& [where, program] : queries) {
    Output r = cramq({"query", db(), "--format", "csv", "-e", program});
    EXPECT_EQ(r.code, 0) << where << "\n" << program << r.err;
    std::size_t lines = 0;
    for (char c : r.out) lines += c == '\n';
    EXPECT_GE(lines, 2u) << "no answers for the example at " << where << "\n" << program;
    EXPECT_THAT(r.err, Not(HasSubstr("W002"))) << where;
    // Tasks print as their paths, never as row ids, unless --ids asks (#15 item 3).
    EXPECT_THAT(r.out, Not(HasSubstr("Task#"))) << where << "\n" << r.out;
  }
}

}  // namespace
}  // namespace cramq::testing
