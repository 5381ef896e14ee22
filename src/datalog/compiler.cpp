#include "compiler.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "cramq/core/text_file.h"
#include "lexer.h"
#include "parser.h"
#include "plan.h"

namespace cramq::datalog {

const std::vector<std::string>& pass_names_in_order() {
  static const std::vector<std::string> kPasses = {"lex", "parse", "resolve", "check", "plan", "lower"};
  return kPasses;
}

namespace {

// Lexes and parses one source, then the files it includes (each once), into `units`.
void load_unit(SourceSet& sources, std::vector<std::shared_ptr<const Unit>>& units, DiagnosticSink& sink,
               const NamedText& text, bool is_main, const std::vector<std::string>& include_dirs,
               std::set<std::string>& seen, std::string* token_dump, std::string* parse_dump) {
  int source = sources.add(text.name, text.text);
  std::vector<Token> tokens = lex(source, sources.get(source).text, sink);
  if (token_dump) *token_dump += dump_tokens(tokens);
  auto unit = std::make_shared<Unit>();
  unit->program = parse(tokens, sink);
  unit->is_main = is_main;
  unit->library = text.library;
  if (parse_dump) *parse_dump += dump_program(unit->program);
  std::vector<Include> includes = unit->program.includes;
  units.push_back(std::move(unit));
  namespace fs = std::filesystem;
  for (const Include& inc : includes) {
    std::string name = inc.name;
    if (fs::path(name).extension() != ".dl") name += ".dl";
    std::vector<std::string> dirs;
    fs::path here = fs::path(text.name).parent_path();
    dirs.push_back(here.empty() ? "." : here.string());
    dirs.insert(dirs.end(), include_dirs.begin(), include_dirs.end());
    std::string found;
    for (const std::string& d : dirs) {
      std::error_code ec;
      fs::path p = fs::path(d) / name;
      if (fs::is_regular_file(p, ec)) {
        found = fs::weakly_canonical(p, ec).string();
        break;
      }
    }
    if (found.empty()) {
      std::string where;
      for (const std::string& d : dirs) where += (where.empty() ? "" : ", ") + d;
      sink.error("E022", inc.span, "cannot find rule file `" + name + "`", {"searched: " + where});
      continue;
    }
    if (!seen.insert(found).second) continue;
    NamedText included;
    included.name = found;
    included.library = text.library;
    auto read = read_text_file(found, "rule file");
    if (!read) {
      sink.error("E022", inc.span, "cannot read rule file `" + found + "`: " + read.status().message());
      continue;
    }
    included.text = std::move(*read);
    load_unit(sources, units, sink, included, false, include_dirs, seen, nullptr, nullptr);
  }
}

// The predicates a program can reach: every predicate named in a unit outside the library (and the one
// to print), and, through the library's rules for those, the predicates those rules use.
std::set<std::string> reachable_predicates(const std::vector<std::shared_ptr<const Unit>>& units,
                                           const std::string& print_predicate) {
  std::set<std::string> needed;
  auto add_clause = [&](const Clause& c) {
    if (c.kind != ClauseKind::kQuery) needed.insert(c.head.pred);
    for (const Literal& l : c.body)
      if (l.kind != LiteralKind::kCompare) needed.insert(l.atom.pred);
  };
  for (const auto& u : units)
    if (!u->library)
      for (const Clause& c : u->program.clauses) add_clause(c);
  if (!print_predicate.empty()) needed.insert(print_predicate);
  for (std::size_t before = 0; before != needed.size();) {
    before = needed.size();
    for (const auto& u : units)
      if (u->library)
        for (const Clause& c : u->program.clauses)
          if (needed.count(c.head.pred)) add_clause(c);
  }
  return needed;
}

// `units` with the library's unreachable rules left out (a library unit that keeps all of its rules
// is shared, not copied).
std::vector<std::shared_ptr<const Unit>> without_unreachable_library_rules(
    const std::vector<std::shared_ptr<const Unit>>& units, const std::string& print_predicate) {
  const std::set<std::string> needed = reachable_predicates(units, print_predicate);
  std::vector<std::shared_ptr<const Unit>> out;
  for (const auto& u : units) {
    const auto& clauses = u->program.clauses;
    const bool all = !u->library || std::all_of(clauses.begin(), clauses.end(), [&](const Clause& c) {
      return needed.count(c.head.pred) > 0;
    });
    if (all) {
      out.push_back(u);
      continue;
    }
    auto kept = std::make_shared<Unit>();
    kept->library = true;
    kept->program.includes = u->program.includes;
    for (const Clause& c : clauses)
      if (needed.count(c.head.pred)) kept->program.clauses.push_back(c);
    if (!kept->program.clauses.empty()) out.push_back(std::move(kept));
  }
  return out;
}

}  // namespace

std::shared_ptr<const ParsedRules> parse_rules(const std::vector<NamedText>& rules,
                                               const std::vector<std::string>& include_dirs) {
  auto parsed = std::make_shared<ParsedRules>();
  DiagnosticSink sink(parsed->sources);
  for (const NamedText& r : rules)
    load_unit(parsed->sources, parsed->units, sink, r, false, include_dirs, parsed->included, nullptr,
              nullptr);
  parsed->clean = sink.diagnostics().empty();
  return parsed;
}

namespace {

// One pass of the pipeline: `run` does its work and says whether the passes after it can run (false
// on errors, or when there is nothing more to do); `dump` prints what it produced, called only for the
// pass the caller stops after (the dumps print the whole program).
struct Pass {
  const char* name;
  std::function<bool()> run;
  std::function<std::string()> dump;
};

std::unique_ptr<Compilation> compile_units(const CompileInput& input, TermCatalog* catalog,
                                           const SqlDialect* dialect, bool prune_library) {
  auto c = std::make_unique<Compilation>();
  DiagnosticSink sink(c->sources);
  const std::string& stop = input.stop_after;
  std::string tokens, parsed;
  int main_source = 0;
  auto lex_and_parse = [&] {
    // Rule files first; includes are parsed where they appear.
    std::set<std::string> seen;
    if (input.parsed_rules && input.parsed_rules->clean) {
      // Source ids in the parsed units index this copy of their sources; the main program comes after.
      c->sources = input.parsed_rules->sources;
      c->units = input.parsed_rules->units;
      seen = input.parsed_rules->included;
    } else {
      for (const NamedText& rules : input.rules)
        load_unit(c->sources, c->units, sink, rules, false, input.include_dirs, seen, nullptr, nullptr);
    }
    main_source = static_cast<int>(c->sources.size());  // load_unit adds the main text, then its includes
    load_unit(c->sources, c->units, sink, input.main, true, input.include_dirs, seen,
              stop == "lex" ? &tokens : nullptr, stop == "parse" ? &parsed : nullptr);
    return true;
  };
  auto resolve_pass = [&] {
    if (prune_library) c->units = without_unreachable_library_rules(c->units, input.print_predicate);
    std::vector<const Unit*> units;
    for (const auto& u : c->units) units.push_back(u.get());
    resolve(units, input.csv, input.print_predicate, c->resolved, sink);
    if (!sink.has_errors() && c->resolved.query_pred.empty() && stop.empty() && catalog) {
      sink.error("E023", Span{main_source, 0, 0}, "nothing to answer: the program has no query",
                 {"add a query (`?- Body.` or `Body.`), or name a predicate to print"});
    }
    return true;
  };
  auto check_pass = [&] {
    check(c->resolved, sink);
    // Without a database (a listing of predicates, a check of rule files) nothing is planned or lowered.
    return (catalog && dialect && !c->resolved.query_pred.empty()) || stop == "plan";
  };
  bool timed_out = false;
  auto plan_pass = [&] {
    timed_out = !plan(c->resolved, input.statistics, input.deadline);
    return catalog && dialect;
  };
  auto lower_pass = [&] {
    c->lowered = lower(c->resolved, *dialect, *catalog, sink, input.statistics, input.count_prefixes);
    c->lowered_ready = !sink.has_errors();
    return true;
  };
  const std::vector<Pass> passes = {
      {"lex", lex_and_parse, [&] { return tokens; }},
      {"parse", [] { return true; }, [&] { return parsed; }},
      {"resolve", resolve_pass, [&] { return dump_resolved(c->resolved); }},
      {"check", check_pass, [&] { return dump_resolved(c->resolved); }},
      {"plan", plan_pass, [&] { return dump_resolved(c->resolved); }},
      {"lower", lower_pass, [&] { return dump_lowered(c->lowered, *dialect); }},
  };
  for (const Pass& pass : passes) {
    if (input.deadline && std::chrono::steady_clock::now() > *input.deadline) timed_out = true;
    if (!timed_out) {
      const bool more = pass.run();
      if (stop == pass.name) {
        c->dump = pass.dump();
        break;
      }
      if (!more || sink.has_errors()) break;
    }
    if (timed_out) {
      c->timed_out = true;
      sink.error("E024", Span{}, std::string("timed out while compiling (in the ") + pass.name + " pass)",
                 {"raise the limit with --timeout"});
      break;
    }
  }
  c->ok = !sink.has_errors();
  c->diagnostics = sink.take();
  return c;
}

}  // namespace

std::unique_ptr<Compilation> compile(const CompileInput& input, TermCatalog* catalog,
                                     const SqlDialect* dialect) {
  // A run compiles only the library rules its program reaches: checking and lowering all of them was
  // a fixed cost of every query. Pass dumps and predicate listings see the whole library.
  const bool prune = ((catalog && dialect) || input.prune_library) && input.stop_after.empty();
  auto c = compile_units(input, catalog, dialect, prune);
  // With an error, compile again with everything, so that the diagnostics are those of the whole
  // program ("did you mean" names library predicates the program does not reach).
  if (prune && !c->ok) return compile_units(input, catalog, dialect, false);
  return c;
}

}  // namespace cramq::datalog
