// Writes a log with the installed cramq::log and reads it back: exit 0 when every event returns.
#include <cstdio>

#include "cramq/log/reader.h"
#include "cramq/log/writer.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  cramq::log::WriterOptions options;
  options.path = argv[1];
  auto writer = cramq::log::Writer::open(options, {});
  if (!writer.is_ok()) return 3;
  auto& w = **writer;
  cramq::log::TermId goal = w.term(cramq::Term::compound("Achieve", {cramq::Term::atom("Cup1")}));
  cramq::log::TaskId task = w.new_task_id();
  w.task_begin(task, cramq::log::kNoTask, w.symbol("achieve"), goal, 0);
  w.task_end(task, cramq::log::TaskStatus::kDone, cramq::log::kNoTerm, 1000);
  if (!w.close().is_ok()) return 4;
  auto reader = cramq::log::Reader::open(argv[1]);
  if (!reader.is_ok()) return 5;
  cramq::log::Record record;
  while (*(*reader)->next(record)) {
  }
  std::printf("consumer: %llu events, %s\n", static_cast<unsigned long long>((*reader)->stats().events),
              cramq::log::integrity_name((*reader)->stats().integrity));
  return (*reader)->stats().events == 2 && (*reader)->stats().integrity == cramq::log::Integrity::kComplete ? 0 : 1;
}
