#include "cramq/log/inspect.h"

#include <nlohmann/json.hpp>

#include <cstdint>

namespace cramq::log {
namespace {

class CollectingReporter final : public Reporter {
 public:
  explicit CollectingReporter(std::vector<DamageReport>& out) : out_(out) {}
  void corruption(std::uint64_t offset, std::uint64_t bytes, const std::string& reason) override {
    out_.push_back({false, offset, bytes, reason});
  }
  void truncated(std::uint64_t offset, const std::string& reason) override {
    out_.push_back({true, offset, 0, reason});
  }

 private:
  std::vector<DamageReport>& out_;
};

}  // namespace

std::uint64_t LogInfo::duration() const {
  if (stats.events == 0 || stats.last_time <= stats.first_time) return 0;
  // Both are int64 and last > first, so the difference fits uint64 (computed modulo 2^64).
  return static_cast<std::uint64_t>(stats.last_time) - static_cast<std::uint64_t>(stats.first_time);
}

double LogInfo::compression_ratio() const {
  if (stats.file_bytes == 0 || stats.bytes_uncompressed == 0) return 0.0;
  return static_cast<double>(stats.bytes_uncompressed) / static_cast<double>(stats.file_bytes);
}

Result<LogInfo> inspect_log(const std::string& path) {
  LogInfo info;
  CollectingReporter reporter(info.reports);
  auto reader = Reader::open(path, &reporter);
  if (!reader.is_ok()) return reader.status();
  info.header = (*reader)->header();
  auto meta = nlohmann::json::parse(info.header.metadata_json, nullptr, false);
  if (meta.is_object()) {
    if (meta.contains("name") && meta["name"].is_string()) info.name = meta["name"].get<std::string>();
    if (meta.contains("scenario") && meta["scenario"].is_string()) {
      info.scenario = meta["scenario"].get<std::string>();
    }
  }
  Record record;
  for (;;) {
    auto more = (*reader)->next(record);
    if (!more.is_ok()) return more.status();
    if (!*more) break;
    ++info.counts[record.index()];
  }
  info.stats = (*reader)->stats();
  return info;
}

}  // namespace cramq::log
