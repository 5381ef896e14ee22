// Reading a whole log for its facts: what `cramq info` and `cramq verify` show. Streams the file
// (memory bounded like the Reader) and collects every damage report with its offset.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/log/reader.h"
#include "cramq/log/records.h"

namespace cramq::log {

struct DamageReport {
  bool truncation = false;  // false: corruption
  std::uint64_t offset = 0;
  std::uint64_t bytes = 0;  // skipped (corruption only)
  std::string reason;
};

struct LogInfo {
  EpisodeHeader header;
  std::string name;      // metadata "name", "" when absent
  std::string scenario;  // metadata "scenario", "" when absent
  // Events by Record alternative index (records.h order): counts[2] is task_begin, ...
  std::array<std::uint64_t, std::variant_size_v<Record>> counts{};
  ReadStats stats;
  std::vector<DamageReport> reports;
  // last_time - first_time in ns, exact: the times are any int64, so the span can exceed INT64_MAX
  // (up to 2^64 - 1; #14 item 21). 0 without events.
  std::uint64_t duration() const;
  // Uncompressed record bytes per byte of file (0 for an empty log).
  double compression_ratio() const;
};

// Errors: those of Reader::open (NotFound, IOError, Corruption "not a cramq log", NotSupported) and
// IOError while reading. Damage is not an error: it is in `reports` and stats.integrity.
Result<LogInfo> inspect_log(const std::string& path);

}  // namespace cramq::log
