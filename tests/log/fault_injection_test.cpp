// Fault injection for the Writer (issue 14, "structural fixes"): a sink that keeps the bytes in memory
// and fails at byte N. Whatever N, the writer reports the error (flush/close/status) and what reached
// "disk" is a prefix that the Reader salvages: every chunk in it verifies, nothing is invented.
#include <memory>

#include "file_sink.h"
#include "log_test_util.h"
#include "writer_testing.h"

namespace cramq::log::testing {
namespace {

class FailingSink final : public detail::Sink {
 public:
  FailingSink(std::vector<std::uint8_t>& disk, std::uint64_t fail_at) : disk_(disk), fail_at_(fail_at) {}
  Status write(const void* data, std::size_t n) override {
    const auto* p = static_cast<const std::uint8_t*>(data);
    // Like write(2) on a full disk: what fits is written, then the error.
    std::uint64_t room = fail_at_ > disk_.size() ? fail_at_ - disk_.size() : 0;
    std::size_t k = static_cast<std::size_t>(std::min<std::uint64_t>(room, n));
    disk_.insert(disk_.end(), p, p + k);
    if (k < n) return Status::io_error("memory sink: no space left at byte " + std::to_string(disk_.size()));
    return Status::ok();
  }
  Status sync() override { return Status::ok(); }
  Status close() override { return Status::ok(); }
  std::uint64_t offset() const override { return disk_.size(); }

 private:
  std::vector<std::uint8_t>& disk_;
  std::uint64_t fail_at_;
};

struct Written {
  Status status;                    // what close() returned
  std::vector<std::uint8_t> disk;   // what reached the sink
  std::vector<std::string> events;  // describe() of every event handed to the writer
};

Written write_episode(std::uint64_t fail_at, Compression compression) {
  Written out;
  WriterOptions o;
  o.path = "<memory>";
  o.flush_interval = std::chrono::milliseconds(60'000);  // chunks only at flush()
  o.compression = compression;
  auto w = detail::open_writer_with_sink(o, {{}, 0, "{\"name\":\"fault\"}"},
                                         std::make_unique<FailingSink>(out.disk, fail_at));
  if (!w.is_ok()) {
    out.status = w.status();
    return out;
  }
  SymbolId name = (*w)->symbol("achieve");
  SymbolId robot = (*w)->symbol("Robot");
  for (int k = 0; k < 6; ++k) {
    TermId goal = (*w)->term(Term::compound("Achieve", {Term::atom("Cup" + std::to_string(k))}));
    TaskBegin e{static_cast<TaskId>(k + 1), kNoTask, name, goal, k * 1000};
    (*w)->task_begin(e.task, e.parent, e.name, e.goal, e.t);
    out.events.push_back(describe(e));
    for (int i = 0; i < 20; ++i) {
      PoseSample p{robot, k * 1000 + i, Pose{{0.01 * i, 0.5, 0.0}, Eigen::Quaterniond::Identity()}};
      (*w)->pose(p.frame, p.t, p.pose.position, p.pose.orientation);
      out.events.push_back(describe(p));
    }
    (void)(*w)->flush();
  }
  out.status = (*w)->close();
  EXPECT_EQ(out.status.to_string(), (*w)->status().to_string());
  return out;
}

TEST(LogFaultInjection, WriteErrorAtEveryByteLeavesASalvageablePrefix) {
  for (Compression compression : {Compression::kNone, Compression::kZstd}) {
    const Written whole = write_episode(std::numeric_limits<std::uint64_t>::max(), compression);
    ASSERT_TRUE(whole.status.is_ok()) << whole.status.to_string();
    const std::uint64_t size = whole.disk.size();
    for (std::uint64_t n = 0; n < size; n += (n < 200 ? 1 : 7)) {
      Written w = write_episode(n, compression);
      ASSERT_FALSE(w.status.is_ok()) << "fail at " << n;
      EXPECT_EQ(w.status.code(), StatusCode::kIOError);
      ASSERT_EQ(w.disk.size(), n);
      // The header is the only thing the writer cannot do without.
      auto r = Reader::open_bytes(w.disk);
      if (!r.is_ok()) {
        EXPECT_EQ(r.status().code(), StatusCode::kCorruption) << n;
        continue;
      }
      RecordingReporter reporter;
      auto reader = Reader::open_bytes(w.disk, &reporter);
      ASSERT_TRUE(reader.is_ok());
      ReadAll got = read_all(**reader);
      ASSERT_TRUE(got.status.is_ok());
      // A torn tail only: never damage, never an event that was not written, in order.
      EXPECT_EQ(got.stats.integrity, Integrity::kTruncated) << "fail at " << n;
      EXPECT_EQ(reporter.corruptions(), 0) << "fail at " << n;
      ASSERT_LE(got.events.size(), whole.events.size());
      EXPECT_TRUE(std::equal(got.events.begin(), got.events.end(), whole.events.begin())) << "fail at " << n;
    }
  }
}

}  // namespace
}  // namespace cramq::log::testing
