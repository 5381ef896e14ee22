// run_check: one QueryEngine per database (on the connection the caller opened), one engine run per error
// rule, compiled once and evaluated once per episode (RunOptions::per_episode) so that each (episode,
// rule) case gets the time of its own evaluation; findings distributed to the cases.
#include <algorithm>
#include <chrono>
#include <map>

#include "cramq/datalog/engine.h"
#include "cramq/datalog/provenance.h"
#include "cramq/report/check.h"
#include "cramq/report/episode.h"

namespace cramq::report {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

bool is_error_rule(const datalog::PredicateInfo& p) {
  return !p.builtin && p.name.size() > 5 && p.name.ends_with("Error");
}

Finding to_finding(const std::string& rule, const std::vector<datalog::Value>& row) {
  Finding f;
  f.answer = rule + "(";
  for (std::size_t c = 1; c < row.size(); ++c) {  // column 0 is the episode
    f.answer += (c > 1 ? ", " : "") + row[c].text;
    if (f.t < 0 && row[c].kind == datalog::ValueKind::kTime) f.t = row[c].id;
  }
  f.answer += ")";
  return f;
}

// Adds the task, failure and time values of `values` to the finding's evidence, each once.
void add_evidence(const std::vector<datalog::Value>& values, Finding& f) {
  auto add_once = [](std::vector<std::int64_t>& list, std::int64_t v) {
    if (std::find(list.begin(), list.end(), v) == list.end()) list.push_back(v);
  };
  for (const datalog::Value& v : values) {
    if (v.kind == datalog::ValueKind::kTask) add_once(f.tasks, v.id);
    if (v.kind == datalog::ValueKind::kFailure) add_once(f.failures, v.id);
    if (v.kind == datalog::ValueKind::kTime && f.times.size() < 32) add_once(f.times, v.id);
  }
}

void add_proof_evidence(const datalog::ProofNode& node, Finding& f) {
  add_evidence(node.args, f);
  for (const datalog::ProofNode& child : node.children) add_proof_evidence(child, f);
}

}  // namespace

std::string DamagedEpisode::summary() const {
  std::string s = integrity;
  if (!damage.empty()) s += ": " + damage;
  s += "; " + std::to_string(events) + " events salvaged";
  if (events_dropped > 0) s += ", " + std::to_string(events_dropped) + " dropped";
  if (bytes_dropped > 0) s += ", " + std::to_string(bytes_dropped) + " bytes unreadable";
  return s;
}

std::size_t CheckCase::new_findings() const {
  return static_cast<std::size_t>(
      std::count_if(findings.begin(), findings.end(), [](const Finding& f) { return !f.accepted; }));
}

std::size_t CheckReport::new_findings() const {
  std::size_t n = 0;
  for (const CheckCase& c : cases) n += c.new_findings();
  return n;
}

std::size_t CheckReport::accepted_findings() const {
  std::size_t n = 0;
  for (const CheckCase& c : cases) n += c.findings.size() - c.new_findings();
  return n;
}

Result<CheckReport> run_check(const std::vector<store::Database*>& databases,
                              const std::vector<std::string>& sources, const CheckOptions& options,
                              const Baseline& baseline) {
  const auto start = Clock::now();
  CheckReport report;
  datalog::EngineOptions engine_options;
  engine_options.library_dirs = options.library_dirs;
  engine_options.load_library = options.load_library;

  struct Opened {
    std::unique_ptr<datalog::QueryEngine> engine;
    std::vector<EpisodeSummary> episodes;
    std::vector<std::string> rules;
  };
  std::vector<Opened> opened;
  std::size_t total = 0;
  for (store::Database* db : databases) {
    auto engine = datalog::QueryEngine::open(*db, engine_options);
    if (!engine) return engine.status();
    for (const std::string& file : options.rule_files) {
      std::vector<datalog::Diagnostic> diagnostics;
      Status loaded = (*engine)->load_file(file, &diagnostics);
      if (!loaded) {
        return Status(loaded.code(),
                      diagnostics.empty() ? loaded.message() : datalog::render_diagnostics(diagnostics));
      }
    }
    auto predicates = (*engine)->predicates();
    if (!predicates) return predicates.status();
    Opened o;
    for (const datalog::PredicateInfo& p : *predicates) {
      if (is_error_rule(p)) o.rules.push_back(p.name);
    }
    auto episodes = list_episodes(*db);
    if (!episodes) return episodes.status().with_context(db->path());
    o.episodes = std::move(*episodes);
    o.engine = std::move(*engine);
    total += o.rules.size();
    opened.push_back(std::move(o));
  }

  std::size_t done = 0;
  for (std::size_t d = 0; d < opened.size(); ++d) {
    Opened& o = opened[d];
    const std::string& source = d < sources.size() ? sources[d] : databases[d]->path();
    std::map<std::int64_t, std::size_t> first_case;  // episode id -> index of its first case
    for (const EpisodeSummary& e : o.episodes) {
      first_case[e.id] = report.cases.size();
      for (const std::string& rule : o.rules) {
        CheckCase c;
        c.episode_name = e.name;
        c.episode_uuid = e.uuid;
        c.source = source;
        c.log_file = e.source_file;
        c.rule = rule;
        report.cases.push_back(std::move(c));
      }
      if (e.integrity != "complete") {
        report.damaged.push_back(DamagedEpisode{e.name, e.uuid, source, e.source_file, e.integrity, e.damage,
                                                e.events, e.events_dropped, e.bytes_dropped});
      }
    }
    report.episodes += o.episodes.size();
    for (std::size_t r = 0; r < o.rules.size(); ++r) {
      const std::string& rule = o.rules[r];
      datalog::RunOptions run;
      run.predicate = rule;
      run.per_episode = true;
      const auto query_start = Clock::now();
      auto result = o.engine->run("", "<check " + rule + ">", run);
      const double spent = seconds_since(query_start);
      if (!result) return result.status().with_context(rule);
      report.query_seconds += spent;
      report.rule_seconds[rule] += spent;
      // Compiling and the shared part of the evaluation belong to no one episode's case.
      double in_cases = 0.0;
      for (const datalog::EpisodeRun& e : result->episode_runs) {
        auto it = first_case.find(e.episode);
        if (it == first_case.end()) continue;
        report.cases[it->second + r].seconds = e.seconds;
        in_cases += e.seconds;
      }
      report.rule_shared_seconds[rule] += std::max(0.0, spent - in_cases);
      if (result->evaluated_whole) report.rules_evaluated_whole.insert(rule);
      std::vector<datalog::Explanation> explained;
      if (options.explain && !result->rows.empty()) {
        datalog::RunOptions whole = run;
        whole.per_episode = false;
        auto why = datalog::explain(*o.engine, *databases[d], "", "<check " + rule + ">", whole, *result, {});
        if (!why) return why.status().with_context(rule);
        explained = std::move(*why);
      }
      for (std::size_t i = 0; i < result->rows.size(); ++i) {
        const auto& row = result->rows[i];
        if (row.empty()) continue;
        auto it = first_case.find(row[0].id);
        if (it == first_case.end()) continue;
        CheckCase& c = report.cases[it->second + r];
        Finding f = to_finding(rule, row);
        add_evidence(row, f);
        if (i < explained.size()) {
          f.why = datalog::render_proof_text(explained[i].proof);
          add_proof_evidence(explained[i].proof, f);
        }
        f.accepted = baseline.count({c.episode_name, f.answer}) > 0;
        c.findings.push_back(std::move(f));
      }
      if (options.progress) options.progress(++done, total);
    }
    for (const std::string& rule : o.rules) report.rules.push_back(rule);
  }
  std::sort(report.rules.begin(), report.rules.end());
  report.rules.erase(std::unique(report.rules.begin(), report.rules.end()), report.rules.end());
  report.total_seconds = seconds_since(start);
  return report;
}

}  // namespace cramq::report
