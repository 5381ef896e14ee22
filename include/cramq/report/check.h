// `cramq check`: every error rule over every episode, as CI reports (JUnit XML, JSON, Markdown).
//
// Error rules: every predicate visible to the engine (the standard library lib/*.dl, --rules files)
// whose name ends in `Error`, e.g. `UnachievedGoalError(o)`. Each answer row is a finding of that rule
// in the row's episode, rendered in the paper's notation: `UnachievedGoalError(ObjectPlacedAt(Cup1,
// Counter))`. The time at which the problem shows is the first time-valued argument of the answer (so a
// rule that wants a time in its report puts one in its head); a finding without one has no time.
// Baseline: accepted findings, keyed by (episode name, rendered answer) so that a re-recorded episode
// with a new UUID keeps its accepted findings; see read_baseline for the file format.
// Never throws, never prints; progress goes through the callback.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/core/time.h"
#include "cramq/store/database.h"

namespace cramq::report {

struct CheckOptions {
  std::vector<std::string> rule_files;  // extra .dl files with rules (no queries)
  std::vector<std::string>
      library_dirs;          // empty: the engine's default (lib/ of the source tree, installed lib)
  bool load_library = true;  // false: only rule_files
  // Explain every finding (`cramq check --why`, docs/query-language.md "Why"): Finding::why.
  bool explain = false;
  // Called after each (database, rule) query with the number done and the total.
  std::function<void(std::size_t done, std::size_t total)> progress;
};

struct Finding {
  std::string answer;     // `Rule(arg, ...)` in the paper's notation
  TimeNs t = -1;          // when the problem shows; -1: the answer has no time
  bool accepted = false;  // listed in the baseline
  std::string why;        // CheckOptions::explain: the finding's proof as an indented tree
  // The evidence the timeline page highlights: tasks.task and failures.failure ids in the answer and,
  // with CheckOptions::explain, everywhere in its proof; the times the proof cites (at most 32).
  std::vector<std::int64_t> tasks;
  std::vector<std::int64_t> failures;
  std::vector<TimeNs> times;
};

// One JUnit test case: one rule on one episode.
struct CheckCase {
  std::string episode_name;
  std::string episode_uuid;
  std::string source;  // the input (database or log) the episode was read through
  std::string rule;
  std::vector<Finding> findings;
  // Evaluating this rule on this episode alone (datalog::RunOptions::per_episode); 0 for a rule in
  // CheckReport::rules_evaluated_whole.
  double seconds = 0.0;
  std::string log_file;  // the log the episode was imported from (episodes.source_file), or ""

  std::size_t new_findings() const;  // findings not accepted by the baseline
};

// An episode whose log was not read whole: its answers come from what the reader salvaged, so a CI
// report shows it as an error (JUnit <error>, JSON "damaged", Markdown, HTML), never as a clean pass.
struct DamagedEpisode {
  std::string episode_name;
  std::string episode_uuid;
  std::string source;
  std::string log_file;
  std::string integrity;  // truncated | damaged
  std::string damage;     // the reader's first report ("byte 4096: ..."), or ""
  std::int64_t events = 0;
  std::int64_t events_dropped = 0;
  std::int64_t bytes_dropped = 0;

  // One line: "truncated at byte 4096 (...): 1,234 events salvaged, ...".
  std::string summary() const;
};

struct CheckReport {
  std::vector<std::string> rules;       // sorted, unique
  std::vector<CheckCase> cases;         // by episode (in input order, then id), then rule
  std::vector<DamagedEpisode> damaged;  // in the order of the cases' episodes
  std::size_t episodes = 0;
  double total_seconds = 0.0;  // the whole run, including opening and loading rules
  double query_seconds = 0.0;  // inside QueryEngine::run
  // Per rule, summed over databases: its whole run (rule_shared_seconds plus its cases' seconds).
  std::map<std::string, double> rule_seconds;
  // Per rule: compiling it and preparing its evaluations, which no one case's time includes.
  std::map<std::string, double> rule_shared_seconds;
  // Rules that the database could not evaluate one episode at a time at the cost of that episode
  // (datalog::QueryResult::evaluated_whole): evaluated once over all episodes, their cases' seconds
  // are 0 and their whole time is in rule_shared_seconds.
  std::set<std::string> rules_evaluated_whole;

  std::size_t new_findings() const;
  std::size_t accepted_findings() const;
};

// (episode name, answer) pairs.
using Baseline = std::set<std::pair<std::string, std::string>>;

// Baseline file: UTF-8 text, one accepted finding per line, `<episode name><TAB><answer>`; empty lines
// and lines starting with `#` are ignored. InvalidArgument (with file:line) for a line without a tab.
Result<Baseline> read_baseline(const std::string& path);
// The findings of `report` (accepted or not) as a baseline file, sorted, with a header comment.
std::string format_baseline(const CheckReport& report);

// Runs the error rules over every episode of each database (each opened once by the caller and read
// through that one connection). `sources` gives the name each database is reported under (same length
// as `databases`, or empty: the paths). Errors: the engine's (rule files with errors: message =
// rendered diagnostics).
Result<CheckReport> run_check(const std::vector<store::Database*>& databases,
                              const std::vector<std::string>& sources, const CheckOptions& options,
                              const Baseline& baseline = {});

// JUnit XML (Jenkins/Surefire style, tests/report/junit.xsd): a <testsuite> per episode, a <testcase>
// per rule, failing with the new findings (and their times) in the failure text. A case's time= is
// CheckCase::seconds, a suite's the sum of its cases', <testsuites>' the whole run (total_seconds).
std::string format_junit(const CheckReport& report);
std::string format_check_json(const CheckReport& report);
// A CI job summary: totals, a table per rule, the new findings.
std::string format_check_markdown(const CheckReport& report);

}  // namespace cramq::report
