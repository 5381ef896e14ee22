// Explanations (`cramq query --why`, issue 19) beside the query they explain, on a corpus of recorded
// episodes. One command prints the table:
//
//   build/bench/why/why_bench [--dir DIR] [--episodes N] [--bugs M] [--runs R] [--query TEXT]
//
// The corpus: N - M set-table episodes and M with the same-object-twice bug (each has one
// UnachievedGoalError answer, some clean ones have one too), written by `cramq record` and imported
// with `cramq import` into DIR/corpus.db (kept: a second run reuses it). Rows, each the median of R
// runs in one process on one engine (the library parsed once, as in `cramq query`):
//   query            engine.run of the query
//   explain one      explain() of the first answer
//   explain all      explain() of every answer
// with SQLite VM steps (a measure the machine's load does not change) and the ratio to the query.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cramq/datalog/engine.h"
#include "cramq/datalog/provenance.h"
#include "cramq/store/database.h"

namespace {

using namespace cramq;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

int shell(const std::string& command) {
  return std::system(command.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("cost of `cramq query --why` beside the query");
  std::string dir = (fs::temp_directory_path() / "cramq_why_bench").string();
  int episodes = 1000, bugs = 100, runs = 5;
  std::string query = "UnachievedGoalError(o).";
  app.add_option("--dir", dir, "where the corpus and its database are kept");
  app.add_option("--episodes", episodes, "episodes in the corpus");
  app.add_option("--bugs", bugs, "of which recorded with --bug same-object-twice");
  app.add_option("--runs", runs, "runs per row (the median is printed)");
  app.add_option("--query", query, "the query explained");
  CLI11_PARSE(app, argc, argv);

  const std::string cli = CRAMQ_CLI_PATH;
  const std::string db_path = dir + "/corpus.db";
  if (!fs::exists(db_path)) {
    fs::create_directories(dir + "/logs");
    const std::string logs = dir + "/logs";
    if (shell(cli + " record --scenario set-table --seed 1000 --episodes " + std::to_string(episodes - bugs) +
              " -o " + logs + " > /dev/null") != 0)
      return 3;
    for (int b = 0; b < bugs; ++b)
      if (shell(cli + " record --scenario set-table --seed " + std::to_string(5000 + b) +
                " --bug same-object-twice -o " + logs + "/bug-" + std::to_string(b) +
                ".cramlog > /dev/null") != 0)
        return 3;
    if (shell(cli + " import -d " + db_path + " " + logs + " > /dev/null") != 0) return 3;
  }
  auto db = store::Database::open(db_path, store::OpenMode::kReadOnly);
  if (!db.is_ok()) {
    std::fprintf(stderr, "%s\n", db.status().message().c_str());
    return 2;
  }
  auto engine = datalog::QueryEngine::open(**db, datalog::EngineOptions{});
  if (!engine.is_ok()) {
    std::fprintf(stderr, "%s\n", engine.status().message().c_str());
    return 2;
  }
  datalog::QueryEngine& e = **engine;
  const datalog::RunOptions run_options;
  std::vector<double> query_ms, one_ms, all_ms;
  datalog::QueryResult result;
  std::int64_t one_steps = 0, all_steps = 0;
  int one_queries = 0, all_queries = 0;
  for (int r = 0; r < runs; ++r) {
    auto t0 = Clock::now();
    auto q = e.run(query, "<bench>", run_options);
    query_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (!q.is_ok() || q->rows.empty()) {
      std::fprintf(stderr, "the query failed or has no answers: %s\n", q.status().message().c_str());
      return 3;
    }
    result = *q;
    datalog::QueryResult first = result;
    first.rows.resize(1);
    t0 = Clock::now();
    auto one = datalog::explain(e, **db, query, "<bench>", run_options, first, {});
    one_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    t0 = Clock::now();
    auto all = datalog::explain(e, **db, query, "<bench>", run_options, result, {});
    all_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (!one.is_ok() || !all.is_ok()) {
      std::fprintf(stderr, "explain failed: %s\n",
                   (one.is_ok() ? all.status() : one.status()).message().c_str());
      return 3;
    }
    one_steps = (*one)[0].vm_steps;
    one_queries = (*one)[0].witness_queries;
    all_steps = 0;
    all_queries = 0;
    for (const auto& x : *all) {
      all_steps += x.vm_steps;
      all_queries += x.witness_queries;
    }
  }
  const double q = median(query_ms);
  std::printf("%s on %d episodes (%d with the bug): %zu answers; medians of %d runs\n\n", query.c_str(),
              episodes, bugs, result.rows.size(), runs);
  std::printf("%-14s %10s %14s %10s %14s\n", "", "ms", "VM steps", "queries", "x query (ms)");
  std::printf("%-14s %10.2f %14lld %10d %14s\n", "query", q, static_cast<long long>(result.vm_steps), 1,
              "1.00");
  std::printf("%-14s %10.2f %14lld %10d %14.2f\n", "explain one", median(one_ms),
              static_cast<long long>(one_steps), one_queries, median(one_ms) / q);
  std::printf("%-14s %10.2f %14lld %10d %14.2f\n", "explain all", median(all_ms),
              static_cast<long long>(all_steps), all_queries, median(all_ms) / q);
  return 0;
}
