// A real crash: a child process logs events and is killed with SIGKILL at a random moment. Before
// the kill it reports through a pipe how many events it had flushed; every one of those must be read
// back, in order, and nothing that was never written may appear.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <random>
#include <thread>

#include "log_test_util.h"

namespace cramq::log::testing {
namespace {

[[noreturn]] void child(const std::string& path, int fd) {
  WriterOptions o;
  o.path = path;
  o.flush_interval = std::chrono::milliseconds(1);
  o.chunk_bytes = 4096;
  auto w = Writer::open(o, {});
  if (!w.is_ok()) _exit(3);
  Writer& writer = **w;
  // Tell the parent the header is on disk, so that a kill under heavy load still leaves a log.
  std::uint64_t ready = 0;
  if (::write(fd, &ready, sizeof ready) != sizeof ready) _exit(5);
  TermId occasion = writer.term(Term::compound("ObjectVisible", {Term::atom("Cup1")}));
  SymbolId frame = writer.symbol("Robot");
  for (std::uint64_t i = 0;; ++i) {
    // The sequence number travels in every event type used, so the parent can check order.
    if (i % 2 == 0) {
      writer.task_status(i, TaskStatus::kActive, static_cast<TimeNs>(i));
    } else {
      writer.pose(frame, static_cast<TimeNs>(i), Eigen::Vector3d(static_cast<double>(i), 0, 0),
                  Eigen::Quaterniond::Identity());
    }
    if (i % 5 == 0) writer.occasion_begin(occasion, static_cast<TimeNs>(i));
    if (i % 64 == 63) {
      if (!writer.flush().is_ok()) _exit(4);
      std::uint64_t flushed = i + 1;
      if (::write(fd, &flushed, sizeof flushed) != sizeof flushed) _exit(5);
    }
  }
}

TEST(LogCrash, EveryEventFlushedBeforeSigkillIsReadBackAndNothingIsInvented) {
  TempDir dir;
  std::mt19937 rng(2024);
  for (int round = 0; round < 8; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    std::string path = dir.file("crash" + std::to_string(round) + ".cramlog");
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(fds[0]);
      child(path, fds[1]);
    }
    ::close(fds[1]);
    std::uint64_t flushed = 0, v = 0;
    ASSERT_EQ(::read(fds[0], &v, sizeof v), static_cast<ssize_t>(sizeof v)) << "child did not start";
    std::this_thread::sleep_for(std::chrono::milliseconds(20 + rng() % 80));
    ::kill(pid, SIGKILL);
    int wstatus = 0;
    ::waitpid(pid, &wstatus, 0);
    ASSERT_TRUE(WIFSIGNALED(wstatus)) << "child exited with " << WEXITSTATUS(wstatus);
    while (::read(fds[0], &v, sizeof v) == sizeof v) flushed = v;
    ::close(fds[0]);

    RecordingReporter reporter;
    auto r = Reader::open(path, &reporter);
    ASSERT_TRUE(r.is_ok()) << r.status().to_string();
    Record rec;
    std::uint64_t next = 0, occasions = 0;
    while (true) {
      auto more = (*r)->next(rec);
      ASSERT_TRUE(more.is_ok());
      if (!*more) break;
      if (auto* s = std::get_if<TaskStatusChange>(&rec)) {
        ASSERT_EQ(s->task, next) << "out of order or invented";
        ++next;
      } else if (auto* p = std::get_if<PoseSample>(&rec)) {
        ASSERT_EQ(p->pose.position.x(), static_cast<double>(next)) << "out of order or invented";
        ASSERT_EQ(p->t, static_cast<TimeNs>(next));
        ++next;
      } else if (std::holds_alternative<OccasionBegin>(rec)) {
        ++occasions;
      }
    }
    EXPECT_GE(next, flushed) << "lost events that were flushed before the kill";
    // The occasion logged after event i may be just beyond the torn tail.
    EXPECT_LE(occasions, (next + 4) / 5);
    EXPECT_GE(occasions + 1, (next + 4) / 5);
    // A killed writer leaves no summary; a torn last chunk is a truncation, never damage.
    EXPECT_EQ((*r)->stats().integrity, Integrity::kTruncated);
    EXPECT_EQ(reporter.corruptions(), 0);
    EXPECT_EQ(reporter.truncations(), 1);
  }
}

}  // namespace
}  // namespace cramq::log::testing
