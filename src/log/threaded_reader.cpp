// The threaded Reader. The producer owns the inner Reader outright; the consumer owns copies of the
// interning tables, filled from the definition records it yields (the inner Reader yields only the
// first definition of an id, so applying them in order rebuilds the same tables), and never touches
// the inner Reader's state while the producer runs.
#include "threaded_reader.h"

#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "term_tree.h"

namespace cramq::log::detail {
namespace {

// Records per batch: large enough that the queue's lock and wake-ups cost nothing per record, small
// enough that the two threads overlap within a small log.
constexpr std::size_t kBatchRecords = 2048;
// Batches decoded ahead of the consumer: bounds the memory to a few thousand records.
constexpr std::size_t kQueueBatches = 4;

struct Report {
  bool truncation = false;
  std::uint64_t offset = 0;
  std::uint64_t bytes = 0;
  std::string reason;
  std::size_t before = 0;  // told before the batch's record of this index (or after the last)
};

struct Batch {
  std::vector<Record> records;
  std::vector<Report> reports;
  ReadStats stats;  // the inner Reader's, after this batch
  Status error;     // set on the last batch when the file could not be read any more
  bool last = false;
};

// Runs on the producer thread: collects the inner Reader's reports into the batch being filled.
class QueueReporter final : public Reporter {
 public:
  void corruption(std::uint64_t offset, std::uint64_t bytes, const std::string& reason) override {
    pending_.push_back({false, offset, bytes, reason, 0});
  }
  void truncated(std::uint64_t offset, const std::string& reason) override {
    pending_.push_back({true, offset, 0, reason, 0});
  }
  void move_into(Batch& batch) {
    for (Report& r : pending_) {
      r.before = batch.records.size();
      batch.reports.push_back(std::move(r));
    }
    pending_.clear();
  }

 private:
  std::vector<Report> pending_;
};

class ThreadedReader final : public Reader {
 public:
  explicit ThreadedReader(Reporter* reporter) : reporter_(reporter) {
    symbols_.emplace_back();
    symbol_defined_.push_back(false);
    terms_.emplace_back();
    term_defined_.push_back(false);
  }

  ~ThreadedReader() override {
    {
      std::lock_guard lock(mu_);
      stop_ = true;
    }
    room_.notify_all();
    if (producer_.joinable()) producer_.join();
  }

  Status start(const OpenInner& open_inner) {
    Result<std::unique_ptr<Reader>> inner = open_inner(&queue_reporter_);
    if (!inner.is_ok()) return inner.status();
    inner_ = std::move(inner).value();
    header_ = inner_->header();
    stats_ = inner_->stats();
    producer_ = std::thread([this] { produce(); });
    return Status::ok();
  }

  const EpisodeHeader& header() const override { return header_; }

  Result<bool> next(Record& record) override {
    for (;;) {
      if (have_batch_) {
        tell_reports(position_);
        if (position_ < batch_.records.size()) {
          record = std::move(batch_.records[position_++]);
          learn(record);
          return true;
        }
        if (batch_.last) {
          if (!batch_.error.is_ok()) return batch_.error;
          return false;
        }
        have_batch_ = false;
      }
      take_batch();
    }
  }

  std::string_view symbol(SymbolId id) const override {
    if (id >= symbols_.size() || !symbol_defined_[id]) return {};
    return symbols_[id];
  }
  const TermDef* term_def(TermId id) const override {
    if (id == kNoTerm || id >= terms_.size() || !term_defined_[id]) return nullptr;
    return &terms_[id];
  }
  Term term(TermId id) const override { return term_tree(*this, id); }
  const ReadStats& stats() const override { return stats_; }

 private:
  void produce() {
    for (;;) {
      Batch batch;
      batch.records.reserve(kBatchRecords);
      while (batch.records.size() < kBatchRecords) {
        Record record;
        Result<bool> more = inner_->next(record);
        queue_reporter_.move_into(batch);
        if (!more.is_ok()) {
          batch.error = more.status();
          batch.last = true;
          break;
        }
        if (!*more) {
          batch.last = true;
          break;
        }
        batch.records.push_back(std::move(record));
      }
      batch.stats = inner_->stats();
      const bool last = batch.last;
      {
        std::unique_lock lock(mu_);
        room_.wait(lock, [&] { return stop_ || queue_.size() < kQueueBatches; });
        if (stop_) return;
        queue_.push_back(std::move(batch));
      }
      ready_.notify_one();
      if (last) return;
    }
  }

  void take_batch() {
    {
      std::unique_lock lock(mu_);
      ready_.wait(lock, [&] { return !queue_.empty(); });
      batch_ = std::move(queue_.front());
      queue_.pop_front();
    }
    room_.notify_one();
    have_batch_ = true;
    position_ = 0;
    next_report_ = 0;
    // The counts run ahead of the record yielded by at most one batch; they are exact at the end.
    stats_ = batch_.stats;
  }

  // Tells the caller's Reporter what the inner Reader reported before the record at `index`.
  void tell_reports(std::size_t index) {
    while (next_report_ < batch_.reports.size() && batch_.reports[next_report_].before <= index) {
      const Report& r = batch_.reports[next_report_++];
      if (reporter_ == nullptr) continue;
      if (r.truncation) {
        reporter_->truncated(r.offset, r.reason);
      } else {
        reporter_->corruption(r.offset, r.bytes, r.reason);
      }
    }
  }

  void learn(const Record& record) {
    if (const auto* s = std::get_if<SymbolDef>(&record)) {
      if (s->id >= symbols_.size()) {
        symbols_.resize(s->id + 1);
        symbol_defined_.resize(s->id + 1, false);
      }
      symbols_[s->id] = s->text;
      symbol_defined_[s->id] = true;
    } else if (const auto* t = std::get_if<TermDef>(&record)) {
      if (t->id >= terms_.size()) {
        terms_.resize(t->id + 1);
        term_defined_.resize(t->id + 1, false);
      }
      terms_[t->id] = *t;
      term_defined_[t->id] = true;
    }
  }

  Reporter* reporter_;
  QueueReporter queue_reporter_;   // producer thread only (after start)
  std::unique_ptr<Reader> inner_;  // producer thread only (after start)
  std::thread producer_;

  std::mutex mu_;
  std::condition_variable ready_;
  std::condition_variable room_;
  std::deque<Batch> queue_;
  bool stop_ = false;

  // Consumer thread only.
  EpisodeHeader header_;
  ReadStats stats_;
  Batch batch_;
  bool have_batch_ = false;
  std::size_t position_ = 0;
  std::size_t next_report_ = 0;
  std::vector<std::string> symbols_;
  std::vector<bool> symbol_defined_;
  std::vector<TermDef> terms_;
  std::vector<bool> term_defined_;
};

}  // namespace

Result<std::unique_ptr<Reader>> decode_on_thread(const OpenInner& open_inner, Reporter* reporter) {
  auto reader = std::make_unique<ThreadedReader>(reporter);
  CRAMQ_RETURN_IF_ERROR(reader->start(open_inner));
  return std::unique_ptr<Reader>(std::move(reader));
}

}  // namespace cramq::log::detail
