// The episode log benchmark (issue 2): one command, one table.
//   producer cost per event (median, p99) for task/occasion events and pose samples, 1 and 2 threads,
//   heap allocations on the hot path (operator new is counted in this binary),
//   sustained throughput to disk with zstd, bytes/event on a realistic mix and a 100 Hz pose stream,
//   and side by side the same work as JSON lines through a buffered fwrite (the baseline).
// Usage: log_bench [--quick] [--dir DIR]   (DIR for the temporary logs; default /tmp)
#include <x86intrin.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <new>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cramq/log/jsonl.h"
#include "cramq/log/reader.h"
#include "cramq/log/writer.h"

// ---------------- allocation counting ----------------
namespace {
std::atomic<std::uint64_t> g_allocations{0};
thread_local bool t_counting = false;
thread_local std::uint64_t t_allocations = 0;
}  // namespace

void* operator new(std::size_t n) {
  if (t_counting) ++t_allocations;
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  if (t_counting) ++t_allocations;
  std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return operator new(n, a);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

namespace {

using namespace cramq;
using namespace cramq::log;
using Clock = std::chrono::steady_clock;

// ---------------- timing ----------------
double g_ns_per_tick = 0;
double g_tick_overhead = 0;

void calibrate() {
  auto t0 = Clock::now();
  std::uint64_t c0 = __rdtsc();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::uint64_t c1 = __rdtsc();
  auto t1 = Clock::now();
  g_ns_per_tick = std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(c1 - c0);
  std::vector<std::uint64_t> d(100000);
  for (auto& x : d) {
    std::uint64_t a = __rdtsc();
    _mm_lfence();
    std::uint64_t b = __rdtsc();
    x = b - a;
  }
  std::sort(d.begin(), d.end());
  g_tick_overhead = static_cast<double>(d[d.size() / 2]);
}

struct Percentiles {
  double median = 0, p99 = 0;
};
Percentiles percentiles(std::vector<double>& ns) {
  if (ns.empty()) return {};
  std::sort(ns.begin(), ns.end());
  return {ns[ns.size() / 2], ns[std::min(ns.size() - 1, ns.size() * 99 / 100)]};
}

// The timer of this machine may tick coarsely (a virtualised TSC), so calls are timed in batches of
// kBatch and each batch contributes its mean per call: medians are exact, p99 is the 99th percentile
// of 16-call means (a single slow call shows diluted by 16).
constexpr int kBatch = 16;

template <typename F>
void timed_batch(std::vector<double>& out, F&& f) {
  std::uint64_t a = __rdtsc();
  _mm_lfence();
  for (int k = 0; k < kBatch; ++k) f(k);
  _mm_lfence();
  std::uint64_t b = __rdtsc();
  out.push_back(std::max(0.0, (static_cast<double>(b - a) - g_tick_overhead) * g_ns_per_tick / kBatch));
}

// ---------------- workloads ----------------
struct Vocabulary {
  SymbolId achieve, navigate, robot;
  std::vector<TermId> goals, occasions;
  explicit Vocabulary(Writer& w) {
    achieve = w.symbol("achieve");
    navigate = w.symbol("navigate");
    robot = w.symbol("Robot");
    for (int i = 0; i < 16; ++i) {
      std::string obj = "Cup" + std::to_string(i);
      goals.push_back(w.term(Term::compound("Achieve", {Term::compound("ObjectInHand", {Term::atom(obj)})})));
      occasions.push_back(w.term(Term::compound("Loc", {Term::atom(obj), Term::atom("Table")})));
    }
  }
};

// One "task/occasion" event: the mix of task and occasion records an executor writes per subtask.
inline void task_event(Writer& w, const Vocabulary& v, std::uint64_t i, TimeNs t) {
  switch (i % 5) {
    case 0:
      w.task_begin(i, i / 7, v.achieve, v.goals[i % 16], t);
      break;
    case 1:
      w.task_status(i - 1, TaskStatus::kActive, t);
      break;
    case 2:
      w.occasion_begin(v.occasions[i % 16], t);
      break;
    case 3:
      w.occasion_end(v.occasions[(i - 1) % 16], t);
      break;
    default:
      w.task_end(i - 4, TaskStatus::kDone, kNoTerm, t);
      break;
  }
}

// A robot's 100 Hz pose at sample i: drives straight lines at 0.5 m/s, turns in place, stops.
struct Trajectory {
  double x = 0, y = 0, yaw = 0;
  void step(std::uint64_t i) {
    std::uint64_t phase = (i / 300) % 4;  // 3 s per phase
    if (phase == 0 || phase == 2) {
      x += 0.005 * std::cos(yaw);
      y += 0.005 * std::sin(yaw);
    } else if (phase == 1) {
      yaw += std::numbers::pi / 2 / 300;  // a quarter turn in 3 s
    }                                     // phase 3: standing still
  }
  Eigen::Vector3d position() const { return {x, y, 0.0}; }
  Eigen::Quaterniond orientation() const {
    return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  }
};

struct ProducerResult {
  std::vector<double> ns;
  std::uint64_t allocations = 0;
};

enum class Kind { kTask, kPose };

// Each of `threads` producers writes `n` events of `kind` into one writer on disk (zstd), timing each call.
std::vector<ProducerResult> producer_cost(const std::string& path, Kind kind, int threads, std::uint64_t n) {
  WriterOptions o;
  o.path = path;
  auto w = Writer::open(o, {});
  if (!w.is_ok()) {
    std::fprintf(stderr, "%s\n", w.status().to_string().c_str());
    std::exit(1);
  }
  Vocabulary v(**w);
  std::vector<ProducerResult> results(static_cast<std::size_t>(threads));
  std::vector<std::thread> pool;
  for (int t_index = 0; t_index < threads; ++t_index) {
    pool.emplace_back([&, thread_index = t_index] {
      Writer& wr = **w;
      ProducerResult& r = results[static_cast<std::size_t>(thread_index)];
      r.ns.reserve(n);
      Trajectory traj;
      // Warm up: registers this thread's buffer (the one allocation, by design).
      wr.task_status(1, TaskStatus::kActive, 0);
      t_allocations = 0;
      t_counting = true;
      Eigen::Vector3d ps[kBatch];
      Eigen::Quaterniond qs[kBatch];
      for (std::uint64_t i = 0; i + kBatch <= n; i += kBatch) {
        if (kind == Kind::kTask) {
          timed_batch(r.ns, [&](int k) {
            task_event(wr, v, i + static_cast<std::uint64_t>(k) + 10, static_cast<TimeNs>(i + k) * 1000);
          });
        } else {
          for (int k = 0; k < kBatch; ++k) {
            traj.step(i + static_cast<std::uint64_t>(k));
            ps[k] = traj.position();
            qs[k] = traj.orientation();
          }
          timed_batch(
              r.ns, [&](int k) { wr.pose(v.robot, static_cast<TimeNs>(i + k) * 10'000'000, ps[k], qs[k]); });
        }
      }
      t_counting = false;
      r.allocations = t_allocations;
    });
  }
  for (auto& t : pool) t.join();
  if (!(*w)->close().is_ok()) std::exit(1);
  return results;
}

// The baseline: the same events as JSON lines, formatted with snprintf into a 1 MiB-buffered FILE*.
std::vector<double> baseline_cost(const std::string& path, Kind kind, std::uint64_t n,
                                  std::uint64_t* allocations) {
  FILE* f = std::fopen(path.c_str(), "w");
  static char buffer[1 << 20];
  std::setvbuf(f, buffer, _IOFBF, sizeof buffer);
  std::vector<double> ns;
  ns.reserve(n);
  Trajectory traj;
  char line[512];
  t_allocations = 0;
  t_counting = true;
  Eigen::Vector3d ps[kBatch];
  Eigen::Quaterniond qs[kBatch];
  for (std::uint64_t i0 = 0; i0 + kBatch <= n; i0 += kBatch) {
    if (kind == Kind::kTask) {
      timed_batch(ns, [&](int k) {
        std::uint64_t i = i0 + static_cast<std::uint64_t>(k);
        TimeNs t = static_cast<TimeNs>(i) * 1000;
        int len = std::snprintf(
            line, sizeof line,
            "{\"type\":\"task_begin\",\"t\":%lld,\"task\":%llu,\"parent\":%llu,\"name\":\"achieve\","
            "\"goal\":{\"functor\":\"Achieve\",\"args\":[{\"functor\":\"ObjectInHand\",\"args\":[\"Cup%d\"]}]"
            "}}\n",
            static_cast<long long>(t), static_cast<unsigned long long>(i),
            static_cast<unsigned long long>(i / 7), static_cast<int>(i % 16));
        std::fwrite(line, 1, static_cast<std::size_t>(len), f);
      });
    } else {
      for (int k = 0; k < kBatch; ++k) {
        traj.step(i0 + static_cast<std::uint64_t>(k));
        ps[k] = traj.position();
        qs[k] = traj.orientation();
      }
      timed_batch(ns, [&](int k) {
        TimeNs t = static_cast<TimeNs>(i0 + static_cast<std::uint64_t>(k)) * 10'000'000;
        const Eigen::Vector3d& p = ps[k];
        const Eigen::Quaterniond& q = qs[k];
        int len = std::snprintf(line, sizeof line,
                                "{\"type\":\"pose\",\"t\":%lld,\"frame\":\"Robot\",\"pose\":[%.17g,%.17g,%."
                                "17g,%.17g,%.17g,%.17g,%.17g]}\n",
                                static_cast<long long>(t), p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z());
        std::fwrite(line, 1, static_cast<std::size_t>(len), f);
      });
    }
  }
  t_counting = false;
  *allocations = t_allocations;
  std::fclose(f);
  return ns;
}

// ---------------- size and throughput ----------------
struct SizeResult {
  std::uint64_t events = 0, log_bytes = 0, jsonl_bytes = 0;
};

// A realistic episode mix: 100 Hz robot poses, and per second a few tasks with their goals, status
// changes, occasions, designators, perception events and a fluent.
std::vector<Pose> trajectory_poses(std::uint64_t seconds) {
  std::vector<Pose> out;
  out.reserve(seconds * 100);
  Trajectory traj;
  for (std::uint64_t i = 0; i < seconds * 100; ++i) {
    traj.step(i);
    out.push_back(Pose{traj.position(), traj.orientation()});
  }
  return out;
}

// The poses are computed beforehand so that timing it measures the writer, not the trigonometry.
void write_mix(Writer& w, const std::vector<Pose>& poses, bool poses_only) {
  const std::uint64_t seconds = poses.size() / 100;
  Vocabulary v(w);
  SymbolId fluent = w.symbol("robot-busy");
  TermId yes = w.atom("True"), no = w.atom("False");
  TermId green = w.term(Term::compound("Color", {Term::atom("Green")}));
  TermId type_cup = w.term(Term::compound("Type", {Term::atom("Cup")}));
  std::uint64_t task = 0, pose_i = 0;
  for (std::uint64_t s = 0; s < seconds; ++s) {
    for (int k = 0; k < 100; ++k, ++pose_i) {
      TimeNs t = static_cast<TimeNs>(pose_i) * 10'000'000;
      w.pose(v.robot, t, poses[pose_i].position, poses[pose_i].orientation);
      if (poses_only || k % 25 != 3) continue;
      // Four times a second: one subtask with its occasions and designator work.
      TaskId id = ++task;
      std::size_t obj = task % 16;
      w.task_begin(id, id > 1 ? id / 2 : 0, v.achieve, v.goals[obj], t + 1000);
      w.task_status(id, TaskStatus::kActive, t + 2000);
      DesignatorId d = w.new_designator_id();
      w.designator_create(d, DesignatorType::kObject, std::span<const TermId>(&type_cup, 1), t + 3000);
      w.designator_property(d, green, true, t + 4000);
      w.designator_resolve(d, v.occasions[obj], t + 5000);
      w.occasion_begin(v.occasions[obj], t + 6000);
      w.fluent(fluent, task % 2 ? yes : no, t + 7000);
      w.event(v.goals[obj], t + 8000);
      w.task_end(id, TaskStatus::kDone, kNoTerm, t + 9000);
      w.occasion_end(v.occasions[(obj + 5) % 16], t + 10000);
    }
  }
}

class CountingBuf : public std::streambuf {
 public:
  std::uint64_t n = 0;

 protected:
  int_type overflow(int_type c) override {
    if (c != traits_type::eof()) ++n;
    return c;
  }
  std::streamsize xsputn(const char*, std::streamsize k) override {
    n += static_cast<std::uint64_t>(k);
    return k;
  }
};

SizeResult size_of(const std::string& path, std::uint64_t seconds, bool poses_only) {
  WriterOptions o;
  o.path = path;
  auto w = Writer::open(o, {});
  write_mix(**w, trajectory_poses(seconds), poses_only);
  if (!(*w)->close().is_ok()) std::exit(1);
  SizeResult r;
  r.events = (*w)->stats().events;
  r.log_bytes = std::filesystem::file_size(path);
  auto reader = Reader::open(path);
  CountingBuf buf;
  std::ostream out(&buf);
  (void)dump_jsonl(**reader, out);
  r.jsonl_bytes = buf.n;
  return r;
}

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

struct Throughput {
  double events_per_s = 0;
  double events_per_cpu_s = 0;  // wall clock is unreliable on a shared machine; CPU time of the process
  std::uint64_t events = 0;
  std::uint64_t bytes = 0;
};

Throughput throughput(const std::string& path, std::uint64_t seconds_of_episode) {
  WriterOptions o;
  o.path = path;
  std::vector<Pose> poses = trajectory_poses(seconds_of_episode);
  auto w = Writer::open(o, {});
  auto t0 = Clock::now();
  double c0 = cpu_seconds();
  write_mix(**w, poses, false);
  if (!(*w)->close().is_ok()) std::exit(1);  // everything compressed and on disk
  double s = std::chrono::duration<double>(Clock::now() - t0).count();
  double cpu = cpu_seconds() - c0;
  Throughput r;
  r.events_per_cpu_s = static_cast<double>((*w)->stats().events) / cpu;
  r.events = (*w)->stats().events;
  r.events_per_s = static_cast<double>(r.events) / s;
  r.bytes = std::filesystem::file_size(path);
  return r;
}

Throughput baseline_throughput(const std::string& path, std::uint64_t events) {
  std::uint64_t allocs = 0;
  auto t0 = Clock::now();
  double c0 = cpu_seconds();
  auto ns = baseline_cost(path, Kind::kPose, events, &allocs);
  double s = std::chrono::duration<double>(Clock::now() - t0).count();
  double cpu = cpu_seconds() - c0;
  return {static_cast<double>(events) / s, static_cast<double>(events) / cpu, events,
          std::filesystem::file_size(path)};
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string dir = "/tmp";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    if (std::strcmp(argv[i], "--dir") == 0 && i + 1 < argc) dir = argv[++i];
  }
  const std::uint64_t n = quick ? 100'000 : 1'000'000;
  const std::uint64_t episode_seconds = quick ? 600 : 6000;
  calibrate();
  std::string base = dir + "/cramq-log-bench-" + std::to_string(::getpid());

  std::printf(
      "cramq episode log benchmark (%s run; %u hardware threads; timer overhead %.1f ns subtracted)\n\n",
      quick ? "quick" : "full", std::thread::hardware_concurrency(), g_tick_overhead * g_ns_per_tick);
  std::printf(
      "Producer cost per event (writer to disk with zstd; baseline: JSON line via snprintf + buffered "
      "fwrite)\n");
  std::printf("%-28s %8s %10s %10s %12s %10s %10s %8s\n", "workload", "threads", "median ns", "p99 ns",
              "allocs/event", "base med", "base p99", "ratio");
  for (Kind kind : {Kind::kTask, Kind::kPose}) {
    std::uint64_t base_allocs = 0;
    auto bns = baseline_cost(base + ".jsonl", kind, n, &base_allocs);
    Percentiles bp = percentiles(bns);
    for (int threads : {1, 2}) {
      auto results = producer_cost(base + ".cramlog", kind, threads, n);
      std::vector<double> all;
      std::uint64_t allocs = 0;
      for (auto& r : results) {
        all.insert(all.end(), r.ns.begin(), r.ns.end());
        allocs += r.allocations;
      }
      Percentiles p = percentiles(all);
      std::printf("%-28s %8d %10.1f %10.1f %12.6f %10.1f %10.1f %7.1fx\n",
                  kind == Kind::kTask ? "task/occasion events" : "pose samples", threads, p.median, p.p99,
                  static_cast<double>(allocs) / static_cast<double>(all.size()), bp.median, bp.p99,
                  bp.median / std::max(p.median, 0.1));
    }
  }

  std::printf("\nSustained throughput to disk (realistic mix, zstd; until close() returns, all on disk)\n");
  Throughput tp = throughput(base + ".cramlog", episode_seconds);
  Throughput btp = baseline_throughput(base + ".jsonl", tp.events);
  std::printf("%-28s %14s %16s %14s\n", "", "events/s wall", "events/CPU-s", "file bytes");
  std::printf("%-28s %14.0f %16.0f %14llu\n", "cramq writer", tp.events_per_s, tp.events_per_cpu_s,
              static_cast<unsigned long long>(tp.bytes));
  std::printf("%-28s %14.0f %16.0f %14llu\n", "JSONL fwrite baseline", btp.events_per_s, btp.events_per_cpu_s,
              static_cast<unsigned long long>(btp.bytes));
  std::printf("%-28s %13.2fx %15.2fx\n", "ratio", tp.events_per_s / btp.events_per_s,
              tp.events_per_cpu_s / btp.events_per_cpu_s);

  std::printf("\nBytes per event (zstd level 3, 1 MiB chunks; JSONL = `cramq dump` of the same log)\n");
  std::printf("%-28s %10s %12s %12s %10s %12s\n", "stream", "events", "log bytes/ev", "JSONL bytes/ev",
              "ratio", "log bytes");
  for (bool poses_only : {false, true}) {
    SizeResult s = size_of(base + ".cramlog", episode_seconds / 2, poses_only);
    double per = static_cast<double>(s.log_bytes) / static_cast<double>(s.events);
    double jper = static_cast<double>(s.jsonl_bytes) / static_cast<double>(s.events);
    std::printf("%-28s %10llu %12.2f %14.1f %9.1fx %12llu\n",
                poses_only ? "100 Hz pose stream" : "realistic mix",
                static_cast<unsigned long long>(s.events), per, jper, jper / per,
                static_cast<unsigned long long>(s.log_bytes));
  }
  std::filesystem::remove(base + ".cramlog");
  std::filesystem::remove(base + ".jsonl");
  return 0;
}
