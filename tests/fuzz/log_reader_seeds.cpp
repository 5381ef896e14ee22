// Writes a few tiny logs as the seed corpus of fuzz_log_reader: usage `fuzz_log_reader_seeds DIR`.
// Small on purpose (libFuzzer mutates small inputs best): every record type, compressed and not, a
// log without summary, and a log with several chunks.
#include <cstdio>
#include <string>

#include "cramq/log/writer.h"

namespace {

using namespace cramq;
using namespace cramq::log;

bool write_seed(const std::string& path, Compression compression, int rounds, bool close) {
  WriterOptions o;
  o.path = path;
  o.compression = compression;
  o.flush_interval = std::chrono::milliseconds(60'000);
  auto w = Writer::open(o, {});
  if (!w.is_ok()) return false;
  Writer& wr = **w;
  SymbolId name = wr.symbol("achieve");
  SymbolId frame = wr.symbol("Robot");
  TermId goal = wr.term(Term::compound("Achieve", {Term::compound("ObjectInHand", {Term::atom("Cup1")})}));
  TermId color = wr.term(Term::compound("Color", {Term::atom("Green")}));
  TermId num = wr.term(Term::compound(
      "N", {Term::integer(-3), Term::real(0.5), Term::string("s"), Term::designator(1), Term::pose(Pose{})}));
  for (int r = 0; r < rounds; ++r) {
    TimeNs t = r * 1000;
    TaskId task = wr.new_task_id();
    wr.task_begin(task, 0, name, goal, t);
    wr.task_status(task, TaskStatus::kActive, t + 1);
    DesignatorId d = wr.new_designator_id();
    wr.designator_create(d, DesignatorType::kObject, std::span<const TermId>(&color, 1), t + 2);
    wr.designator_property(d, color, true, t + 3);
    wr.designator_equate(d, d, t + 4);
    wr.designator_resolve(d, num, t + 5);
    wr.fluent(name, num, t + 6);
    wr.occasion_begin(goal, t + 7);
    wr.event(color, t + 8);
    wr.pose(frame, t + 9, Eigen::Vector3d(1, 2, 3), Eigen::Quaterniond::Identity());
    wr.pose(frame, t + 10, Eigen::Vector3d(1.1, 2, 3), Eigen::Quaterniond::Identity());
    wr.pose(frame, t + 11, Eigen::Vector3d(1.2, 2, 3), Eigen::Quaterniond::Identity());
    FailureAttribute a{name, num};
    wr.failure(wr.new_failure_id(), task, name, std::span<const FailureAttribute>(&a, 1), t + 12);
    wr.annotation(name, "note", t + 13);
    wr.occasion_end(goal, t + 14);
    wr.task_end(task, TaskStatus::kDone, num, t + 15);
    if (!wr.flush().is_ok()) return false;
  }
  if (close) return wr.close().is_ok();
  // Not closed: the process leaves the file without a summary, as after a crash.
  std::fflush(nullptr);
  return wr.flush().is_ok();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  std::string dir = argv[1];
  bool ok = write_seed(dir + "/seed-plain.cramlog", Compression::kNone, 1, true) &&
            write_seed(dir + "/seed-zstd.cramlog", Compression::kZstd, 1, true) &&
            write_seed(dir + "/seed-chunks.cramlog", Compression::kNone, 3, true) &&
            write_seed(dir + "/seed-open.cramlog", Compression::kNone, 1, false);
  return ok ? 0 : 1;
}
