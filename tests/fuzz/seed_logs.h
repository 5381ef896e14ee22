// The seed logs of the log fuzzers: one episode with every record type, written by the Writer.
// Shared by fuzz_log_reader_seeds (whole files) and fuzz_log_records_seeds (their chunk payloads).
#pragma once

#include <cstdio>
#include <string>

#include "cramq/log/writer.h"

namespace cramq::log::fuzz {

// `rounds` flushes (one chunk each) of every event type; `close` false leaves it without a summary.
inline bool write_seed(const std::string& path, Compression compression, int rounds, bool close) {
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

}  // namespace cramq::log::fuzz
