// A small log of a few record chunks (one per flush) and a summary, with the chunk offsets found in
// its bytes; shared by the damage tests.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "cramq/log/format.h"
#include "log_test_util.h"

namespace cramq::log::testing {

// A log of three record chunks (one per flush) and a summary; events carry their index as task id.
struct SmallLog {
  std::vector<std::uint8_t> bytes;
  std::vector<std::uint64_t> chunk_offsets;  // record chunks, then the summary chunk
  std::vector<int> events_per_chunk;
  std::vector<std::string> expected;
};

inline std::vector<std::uint64_t> find_chunks(const std::vector<std::uint8_t>& b) {
  std::vector<std::uint64_t> out;
  for (std::size_t i = 0; i + format::kChunkSync.size() <= b.size(); ++i) {
    if (std::equal(format::kChunkSync.begin(), format::kChunkSync.end(),
                   b.begin() + static_cast<std::ptrdiff_t>(i))) {
      out.push_back(i);
    }
  }
  return out;
}

inline SmallLog make_small_log(const TempDir& dir, Compression compression = Compression::kZstd,
                               std::vector<int> groups = {3, 4, 5}) {
  std::string path = dir.file("small.cramlog");
  WriterOptions o = test_options(path);
  o.flush_interval = std::chrono::milliseconds(60'000);  // chunks only at flush()
  o.compression = compression;
  auto w = Writer::open(o, {});
  EXPECT_TRUE(w.is_ok());
  SymbolId name = (*w)->symbol("achieve");
  TermId goal = (*w)->term(Term::compound("Achieve", {Term::atom("Cup1")}));
  SmallLog log;
  int index = 0;
  for (int n : groups) {
    for (int i = 0; i < n; ++i, ++index) {
      TaskBegin e{static_cast<TaskId>(index + 1), kNoTask, name, goal, index * 1000};
      (*w)->task_begin(e.task, e.parent, e.name, e.goal, e.t);
      log.expected.push_back(describe(e));
    }
    EXPECT_TRUE((*w)->flush().is_ok());
    log.events_per_chunk.push_back(n);
  }
  EXPECT_TRUE((*w)->close().is_ok());
  log.bytes = read_bytes(path);
  log.chunk_offsets = find_chunks(log.bytes);
  EXPECT_EQ(log.chunk_offsets.size(), groups.size() + 1);
  return log;
}

inline ReadAll read_bytes_log(std::vector<std::uint8_t> bytes, RecordingReporter* reporter) {
  auto r = Reader::open_bytes(std::move(bytes), reporter);
  if (!r.is_ok()) {
    ReadAll out;
    out.status = r.status();
    return out;
  }
  return read_all(**r);
}

// The expected events without those of record chunk `chunk`.
inline std::vector<std::string> without_chunk(const SmallLog& log, std::size_t chunk) {
  std::vector<std::string> out;
  std::size_t k = 0;
  for (std::size_t c = 0; c < log.events_per_chunk.size(); ++c) {
    for (int i = 0; i < log.events_per_chunk[c]; ++i, ++k) {
      if (c != chunk) out.push_back(log.expected[k]);
    }
  }
  return out;
}

// The log's bytes with record chunks [first, last) cut out cleanly (nothing else changed).
inline std::vector<std::uint8_t> without_chunk_bytes(const SmallLog& log, std::size_t first,
                                                     std::size_t last) {
  std::vector<std::uint8_t> b = log.bytes;
  b.erase(b.begin() + static_cast<std::ptrdiff_t>(log.chunk_offsets[first]),
          b.begin() + static_cast<std::ptrdiff_t>(log.chunk_offsets[last]));
  return b;
}

}  // namespace cramq::log::testing
