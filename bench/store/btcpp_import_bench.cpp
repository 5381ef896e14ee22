// BehaviorTree.CPP import benchmark (#17 item 5): `cramq import` of the real batch/ (40 runs, each as a
// .btlog and a .btdb), each format beside a .cramlog peer of its own. One command prints the table:
//
//   build/bench/store/btcpp_import_bench [--dir ../shared/real-logs/btcpp/batch] [--runs R]
//                                        [--only ROW]
//
// Each peer holds exactly the records the behaviour-tree reader yields for its format (written through
// cramq::log::Writer beforehand, not timed): the .btdb files lose their last transitions (SqliteLogger
// does not drain its queue) and carry port values and errors the .btlog lacks, so they hold other
// events than the .btlog; each format is compared with the same events, of the same kinds (tasks,
// status changes, failures and, with the example mapping, goals and occasions), as a cramq log. The
// importer's per-episode work (one transaction, the episode row) is the same whatever the format, so
// a peer with another number of events per episode would not measure the reader.
// Each row: the median of --runs imports of all its files, each run into a new database file
// (import_file, one transaction per episode, as `cramq import` does); the rows take turns within each
// run, so that a noisy neighbour falls on all of them. Wall time and CPU time of this process.
// `--only ROW` (cramlog-btlog, btlog, cramlog-btdb, btdb) times one row, for a profiler
// (valgrind --tool=callgrind --toggle-collect='cramq::store::import_file*').
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unordered_map>
#include <variant>
#include <vector>

#include "cramq/btcpp/btcpp.h"
#include "cramq/log/writer.h"
#include "cramq/source/episode_source.h"
#include "cramq/store/database.h"
#include "cramq/store/importer.h"

namespace {

using namespace cramq;

[[noreturn]] void die(const std::string& message) {
  std::fprintf(stderr, "btcpp_import_bench: %s\n", message.c_str());
  std::exit(3);
}

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

// The records of a behaviour-tree episode, written again as a cramq log.
void write_cramlog(log::Reader& reader, const std::string& path) {
  log::WriterOptions options;
  options.path = path;
  log::EpisodeInfo info;
  info.uuid = reader.header().uuid;
  info.wall_clock_start_ns = reader.header().wall_clock_start_ns;
  info.metadata_json = reader.header().metadata_json;
  auto writer = log::Writer::open(options, info);
  if (!writer) die(writer.status().message());
  log::Writer& w = **writer;
  std::unordered_map<log::SymbolId, log::SymbolId> symbols;
  std::unordered_map<log::TermId, log::TermId> terms;
  log::Record record;
  for (;;) {
    auto more = reader.next(record);
    if (!more) die(more.status().message());
    if (!*more) break;
    std::visit(
        [&](const auto& r) {
          using T = std::decay_t<decltype(r)>;
          if constexpr (std::is_same_v<T, log::SymbolDef>) {
            symbols[r.id] = w.symbol(r.text);
          } else if constexpr (std::is_same_v<T, log::TermDef>) {
            terms[r.id] = w.term(reader.term(r.id));
          } else if constexpr (std::is_same_v<T, log::TaskBegin>) {
            w.task_begin(r.task, r.parent, symbols[r.name], r.goal ? terms[r.goal] : log::kNoTerm, r.t);
          } else if constexpr (std::is_same_v<T, log::TaskStatusChange>) {
            w.task_status(r.task, r.status, r.t);
          } else if constexpr (std::is_same_v<T, log::TaskEnd>) {
            w.task_end(r.task, r.outcome, log::kNoTerm, r.t);
          } else if constexpr (std::is_same_v<T, log::Failure>) {
            std::vector<log::FailureAttribute> attributes;
            for (const auto& a : r.attributes) attributes.push_back({symbols[a.name], terms[a.value]});
            w.failure(r.failure, r.task, symbols[r.class_name], attributes, r.t);
          } else if constexpr (std::is_same_v<T, log::OccasionBegin>) {
            w.occasion_begin(terms[r.occasion], r.t);
          } else if constexpr (std::is_same_v<T, log::OccasionEnd>) {
            w.occasion_end(terms[r.occasion], r.t);
          }
        },
        record);
  }
  Status closed = w.close();
  if (!closed) die(closed.message());
}

struct Row {
  std::string name;
  std::string key;  // for --only
  std::vector<std::string> files;
  std::uint64_t episodes = 0;
  std::uint64_t events = 0;
  std::vector<double> walls;  // one per run
  std::vector<double> cpus;
};

// One run of a row: all its files into a new database.
void measure_once(Row& row, const std::string& scratch, const store::ImportOptions& options) {
  const std::string path = scratch + "/bench.db";
  std::filesystem::remove(path);
  auto db = store::Database::open(path, store::OpenMode::kCreate);
  if (!db) die(db.status().message());
  std::uint64_t episodes = 0, events = 0;
  const auto start = std::chrono::steady_clock::now();
  const double cpu0 = cpu_seconds();
  for (const std::string& file : row.files) {
    auto outcomes = store::import_file(**db, file, options);
    if (!outcomes) die(outcomes.status().message());
    for (const auto& o : *outcomes) {
      ++episodes;
      events += o.events;
    }
  }
  row.cpus.push_back(cpu_seconds() - cpu0);
  row.walls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  row.episodes = episodes;
  row.events = events;
  db->reset();
  std::filesystem::remove(path);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The peer of `files`: each episode they hold, written again as a cramq log under `scratch`.
std::vector<std::string> write_peers(const std::vector<std::string>& files, const std::string& scratch,
                                     const store::ImportOptions& options) {
  std::vector<std::string> peers;
  for (const std::string& file : files) {
    auto source = source::open_source(file, options.source);
    if (!source) die(source.status().message());
    const std::filesystem::path p(file);
    for (std::size_t i = 0; i < (*source)->episodes(); ++i) {
      auto reader = (*source)->open(i, nullptr);
      if (!reader) die(reader.status().message());
      peers.push_back(scratch + "/" + p.stem().string() + "-" + p.extension().string().substr(1) + "-" +
                      std::to_string(i) + ".cramlog");
      write_cramlog(**reader, peers.back());
    }
  }
  return peers;
}

}  // namespace

int main(int argc, char** argv) {
  // shared/ beside the source tree, or beside its directory of worktrees.
  std::string dir = std::string(CRAMQ_SOURCE_DIR) + "/../shared/real-logs/btcpp/batch";
  if (!std::filesystem::exists(dir))
    dir = std::string(CRAMQ_SOURCE_DIR) + "/../../shared/real-logs/btcpp/batch";
  std::string map = std::string(CRAMQ_SOURCE_DIR) + "/share/btcpp/set-table-map.json";
  int runs = 5;
  std::string only;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string arg = argv[i];
    if (arg == "--dir") {
      dir = argv[i + 1];
    } else if (arg == "--runs") {
      runs = std::max(1, std::stoi(argv[i + 1]));
    } else if (arg == "--only") {
      only = argv[i + 1];
    } else if (arg == "--map") {
      map = argv[i + 1];
    } else {
      die("unknown option " + arg + " (--dir DIR --runs R --map FILE --only ROW)");
    }
  }
  auto mapping = btcpp::load_mapping(map);
  if (!mapping) die(mapping.status().message());
  store::ImportOptions options;
  options.source.bt_mapping = *mapping;

  Row btlog{".btlog", "btlog", {}, 0, 0, {}, {}}, btdb{".btdb", "btdb", {}, 0, 0, {}, {}};
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string p = entry.path().string();
    if (entry.path().extension() == ".btlog") btlog.files.push_back(p);
    if (entry.path().extension() == ".btdb") btdb.files.push_back(p);
  }
  if (btlog.files.empty()) die(dir + ": no .btlog files");
  if (btdb.files.empty()) die(dir + ": no .btdb files");
  std::sort(btlog.files.begin(), btlog.files.end());
  std::sort(btdb.files.begin(), btdb.files.end());
  const std::string scratch = (std::filesystem::temp_directory_path() / "cramq-btcpp-bench").string();
  std::filesystem::create_directories(scratch);
  Row btlog_peer{".cramlog (the .btlog's events)",
                 "cramlog-btlog",
                 write_peers(btlog.files, scratch, options),
                 0,
                 0,
                 {},
                 {}};
  Row btdb_peer{".cramlog (the .btdb's events)",
                "cramlog-btdb",
                write_peers(btdb.files, scratch, options),
                0,
                0,
                {},
                {}};
  Row* const rows[] = {&btlog_peer, &btlog, &btdb_peer, &btdb};
  if (!only.empty() &&
      std::none_of(std::begin(rows), std::end(rows), [&](const Row* r) { return r->key == only; }))
    die("--only " + only + ": not a row (cramlog-btlog, btlog, cramlog-btdb, btdb)");
  for (int r = 0; r < runs; ++r) {
    for (Row* row : rows) {
      if (only.empty() || row->key == only) measure_once(*row, scratch, options);
    }
  }

  std::printf("cramq import of %s, --map %s, median of %d runs\n\n", dir.c_str(),
              std::filesystem::path(map).filename().c_str(), runs);
  std::printf("| files | episodes | events | wall s | events/s | CPU s | events/CPU-s | vs its .cramlog |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|\n");
  double base = 0.0;
  for (const Row* row : rows) {
    if (row->cpus.empty()) continue;
    const double wall = median(row->walls), cpu = median(row->cpus);
    const double per_cpu = static_cast<double>(row->events) / cpu;
    if (row->key.rfind("cramlog", 0) == 0) base = per_cpu;
    std::printf("| %s | %llu | %llu | %.3f | %.0f | %.3f | %.0f | ", row->name.c_str(),
                static_cast<unsigned long long>(row->episodes), static_cast<unsigned long long>(row->events),
                wall, static_cast<double>(row->events) / wall, cpu, per_cpu);
    if (base > 0.0) {
      std::printf("%.2fx |\n", per_cpu / base);
    } else {
      std::printf("- |\n");
    }
  }
  std::filesystem::remove_all(scratch);
  return 0;
}
