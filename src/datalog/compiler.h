// The compiler pipeline: lex -> parse -> resolve -> check -> plan -> lower, listed in order in compile().
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "diagnostics.h"
#include "lower.h"
#include "passes.h"
#include "statistics_catalog.h"

namespace cramq::datalog {

struct NamedText {
  std::string name;
  std::string text;
  // The installed standard library (lib/*.dl): a compilation leaves out its rules that the program
  // cannot reach. Rule files a user loads are always compiled whole, so that their errors show.
  bool library = false;
};

// Rule files lexed and parsed once, to be shared by many compilations (the engine keeps one for its
// library and loaded files: re-reading them was a fixed cost of every run before its own work).
struct ParsedRules {
  SourceSet sources;
  std::vector<std::shared_ptr<const Unit>> units;
  std::set<std::string> included;  // files loaded by an include, each once
  bool clean = false;              // lexed and parsed without a diagnostic: only then is it used
};

std::shared_ptr<const ParsedRules> parse_rules(const std::vector<NamedText>& rules,
                                               const std::vector<std::string>& include_dirs);

struct CompileInput {
  std::vector<NamedText> rules;  // library files and loaded rule files, in load order (no queries)
  // The same rules already parsed (parse_rules); used instead of `rules` when clean.
  std::shared_ptr<const ParsedRules> parsed_rules;
  NamedText main;  // the program being run (may hold one query)
  std::vector<CsvRelation> csv;
  std::string print_predicate;
  std::vector<std::string> include_dirs;
  // Stop after this pass and put its dump in Compilation::dump ("" = run every pass).
  std::string stop_after;
  // The database's statistics for the plan pass (null: the cost model's defaults).
  const StatisticsCatalog* statistics = nullptr;
  // Checked between passes and between the rules the plan pass orders: past it, compilation stops
  // with error E024 and Compilation::timed_out.
  std::optional<std::chrono::steady_clock::time_point> deadline;
  // Lower also the statements that count each rule prefix's bindings (--explain).
  bool count_prefixes = false;
  // Compile only the library rules the program reaches also without a database (a run always does):
  // explain() reads only those.
  bool prune_library = false;
};

struct Compilation {
  SourceSet sources;
  std::vector<std::shared_ptr<const Unit>> units;
  ResolvedProgram resolved;
  LoweredProgram lowered;
  std::vector<Diagnostic> diagnostics;
  std::string dump;
  bool ok = false;
  bool lowered_ready = false;
  bool timed_out = false;  // CompileInput::deadline passed
};

const std::vector<std::string>& pass_names_in_order();

// `catalog` and `dialect` may be null: the pipeline then stops after check.
std::unique_ptr<Compilation> compile(const CompileInput& input, TermCatalog* catalog,
                                     const SqlDialect* dialect);

}  // namespace cramq::datalog
