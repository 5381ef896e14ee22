// exec_bench: how fast the simulated executor records set-table episodes, and what logging to a file
// costs the executor compared with a null sink — the paper's claim that "recording the execution log
// has no negative influence on the performance of plan execution".
//
//   exec_bench [--episodes N] [--overhead-episodes M] [--rounds R] [--dir DIR]
//
// Part 1 records N set-table episodes (default options, seeds 1..N) exactly as `cramq record` does
// (exec::deterministic_writer_options), one file each, and prints the wall time.
// Part 2 runs the same M episodes R times each way, interleaved (file, null, file, null, ...), with the
// Writer's default options (background thread, as a real executor would run) and with
// WriterOptions::null_sink, and prints the median round times and their ratio.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cramq/exec/scenario.h"

namespace {

using Clock = std::chrono::steady_clock;
namespace exec = cramq::exec;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

struct Totals {
  std::uint64_t tasks = 0, events = 0, bytes = 0;
  double simulated_s = 0;
};

struct Timing {
  double plan_s = 0;   // run_episode: the executor running its plans, producing every event
  double total_s = 0;  // Writer::open + run_episode + close (the background thread's work included)
};

bool run(int first_seed, int count, const std::string& dir, bool deterministic, bool null_sink,
         Totals* totals, Timing* timing = nullptr) {
  for (int i = 0; i < count; ++i) {
    exec::ScenarioOptions o;
    o.seed = static_cast<std::uint64_t>(first_seed + i);
    const std::string path = dir + "/set-table-" + std::to_string(o.seed) + ".cramlog";
    cramq::log::WriterOptions w =
        deterministic ? exec::deterministic_writer_options(path) : cramq::log::WriterOptions{};
    w.path = path;
    w.null_sink = null_sink;
    const auto t0 = Clock::now();
    auto writer = cramq::log::Writer::open(w, exec::episode_info(o));
    if (!writer.is_ok()) {
      std::fprintf(stderr, "exec_bench: %s\n", writer.status().to_string().c_str());
      return false;
    }
    const auto t1 = Clock::now();
    auto s = exec::run_episode(o, **writer);
    const double plan = seconds_since(t1);
    cramq::Status closed = (*writer)->close();
    if (!s.is_ok() || !closed.is_ok()) {
      std::fprintf(stderr, "exec_bench: %s\n", (s.is_ok() ? closed : s.status()).to_string().c_str());
      return false;
    }
    if (timing != nullptr) {
      timing->plan_s += plan;
      timing->total_s += seconds_since(t0);
    }
    if (totals != nullptr) {
      const auto stats = (*writer)->stats();
      totals->tasks += s->tasks;
      totals->events += stats.events;
      totals->bytes += stats.bytes_written;
      totals->simulated_s += static_cast<double>(s->duration) / 1e9;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  int episodes = 1000, overhead_episodes = 100, rounds = 7;
  std::string dir = (std::filesystem::temp_directory_path() / "cramq_exec_bench").string();
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--episodes")
      episodes = std::atoi(argv[i + 1]);
    else if (flag == "--overhead-episodes")
      overhead_episodes = std::atoi(argv[i + 1]);
    else if (flag == "--rounds")
      rounds = std::atoi(argv[i + 1]);
    else if (flag == "--dir")
      dir = argv[i + 1];
    else {
      std::fprintf(stderr,
                   "usage: exec_bench [--episodes N] [--overhead-episodes M] [--rounds R] [--dir DIR]\n");
      return 2;
    }
  }
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);

  Totals totals;
  const auto start = Clock::now();
  if (!run(1, episodes, dir, true, false, &totals)) return 3;
  const double record_s = seconds_since(start);
  std::printf("Recording set-table episodes (default options, as `cramq record` writes them)\n");
  std::printf(
      "| episodes | wall s | episodes/s | tasks/episode | events/episode | simulated s/episode | KB/episode "
      "| budget |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---|\n");
  std::printf("| %d | %.2f | %.0f | %.0f | %.0f | %.1f | %.1f | <= 30 s: %s |\n", episodes, record_s,
              episodes / record_s, static_cast<double>(totals.tasks) / episodes,
              static_cast<double>(totals.events) / episodes, totals.simulated_s / episodes,
              static_cast<double>(totals.bytes) / 1024.0 / episodes, record_s <= 30 ? "met" : "MISSED");

  std::vector<double> file_plan, null_plan, file_total, null_total;
  for (int r = 0; r < rounds; ++r) {
    Timing file, null;
    if (!run(1, overhead_episodes, dir, false, false, nullptr, &file)) return 3;
    if (!run(1, overhead_episodes, dir, false, true, nullptr, &null)) return 3;
    file_plan.push_back(file.plan_s);
    null_plan.push_back(null.plan_s);
    file_total.push_back(file.total_s);
    null_total.push_back(null.total_s);
  }
  std::printf(
      "\nExecutor run time, logging to a file vs. to a null sink (same %d episodes per round, %d rounds "
      "interleaved, medians; default WriterOptions)\n",
      overhead_episodes, rounds);
  std::printf("| what is timed | null sink s/round | file s/round | ratio file/null | budget <= 5%% |\n");
  std::printf("|---|---:|---:|---:|---|\n");
  const auto row = [&](const char* what, const std::vector<double>& f, const std::vector<double>& n,
                       bool budget) {
    const double fm = median(f), nm = median(n);
    const double overhead = (fm / nm - 1.0) * 100.0;
    std::printf("| %s | %.3f | %.3f | %.3f (%+.1f%%) | %s |\n", what, nm, fm, fm / nm, overhead,
                budget ? (overhead <= 5.0 ? "met" : "MISSED") : "(not the claim)");
  };
  row("plan execution (run_episode)", file_plan, null_plan, true);
  row("open + run + close (waits for the disk)", file_total, null_total, false);
  std::filesystem::remove_all(dir);
  return 0;
}
