// Helpers shared by the log tests: temporary files, a Reporter that records what it is told, reading
// a whole log, and a textual form of records that compares every field (pose doubles bit-exactly).
#pragma once

#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/temp_dir.h"
#include "cramq/log/reader.h"
#include "cramq/log/writer.h"

namespace cramq::log::testing {

// TempDir (tests/common/temp_dir.h) with the log tests' prefix.
class TempDir : public cramq::testing::TempDir {
 public:
  TempDir() : cramq::testing::TempDir("cramq-log-test") {}
};

struct Report {
  bool truncation = false;
  std::uint64_t offset = 0;
  std::uint64_t bytes = 0;
  std::string reason;
};

class RecordingReporter : public Reporter {
 public:
  void corruption(std::uint64_t offset, std::uint64_t bytes, const std::string& reason) override {
    reports.push_back({false, offset, bytes, reason});
  }
  void truncated(std::uint64_t offset, const std::string& reason) override {
    reports.push_back({true, offset, 0, reason});
  }
  int corruptions() const {
    int n = 0;
    for (const Report& r : reports) n += r.truncation ? 0 : 1;
    return n;
  }
  int truncations() const {
    int n = 0;
    for (const Report& r : reports) n += r.truncation ? 1 : 0;
    return n;
  }
  std::vector<Report> reports;
};

inline std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
inline void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

inline std::string hex_bits(double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, u);
  return buf;
}

inline std::string pose_text(const Pose& p) {
  return hex_bits(p.position.x()) + "," + hex_bits(p.position.y()) + "," + hex_bits(p.position.z()) + "," +
         hex_bits(p.orientation.w()) + "," + hex_bits(p.orientation.x()) + "," + hex_bits(p.orientation.y()) +
         "," + hex_bits(p.orientation.z());
}

// Every field of an event record, ids as numbers; "" for definitions.
inline std::string describe(const Record& record) {
  std::string s = record_type_name(record);
  auto add = [&s](auto v) { s += " " + std::to_string(v); };
  std::visit(
      [&](const auto& r) {
        using T = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<T, SymbolDef> || std::is_same_v<T, TermDef>) {
          s.clear();
        } else {
          add(r.t);
          if constexpr (std::is_same_v<T, TaskBegin>) {
            add(r.task), add(r.parent), add(r.name), add(r.goal);
          } else if constexpr (std::is_same_v<T, TaskStatusChange>) {
            add(r.task), add(static_cast<int>(r.status));
          } else if constexpr (std::is_same_v<T, TaskEnd>) {
            add(r.task), add(static_cast<int>(r.outcome)), add(r.result);
          } else if constexpr (std::is_same_v<T, Failure>) {
            add(r.failure), add(r.task), add(r.class_name);
            for (const auto& a : r.attributes) add(a.name), add(a.value);
          } else if constexpr (std::is_same_v<T, FluentChange>) {
            add(r.fluent), add(r.value);
          } else if constexpr (std::is_same_v<T, DesignatorCreate>) {
            add(r.designator), add(static_cast<int>(r.type));
            for (TermId p : r.properties) add(p);
          } else if constexpr (std::is_same_v<T, DesignatorProperty>) {
            add(r.designator), add(r.property), add(r.asserted ? 1 : 0);
          } else if constexpr (std::is_same_v<T, DesignatorEquate>) {
            add(r.designator), add(r.previous);
          } else if constexpr (std::is_same_v<T, DesignatorResolve>) {
            add(r.designator), add(r.value);
          } else if constexpr (std::is_same_v<T, OccasionBegin> || std::is_same_v<T, OccasionEnd>) {
            add(r.occasion);
          } else if constexpr (std::is_same_v<T, EventOccurred>) {
            add(r.event);
          } else if constexpr (std::is_same_v<T, PoseSample>) {
            add(r.frame);
            s += " " + pose_text(r.pose);
          } else if constexpr (std::is_same_v<T, Annotation>) {
            add(r.key);
            s += " " + r.text;
          }
        }
      },
      record);
  return s;
}

struct ReadAll {
  std::vector<std::string> events;  // describe() of each event, in file order
  ReadStats stats;
  Status status;
};

inline ReadAll read_all(Reader& reader) {
  ReadAll out;
  Record record;
  for (;;) {
    auto more = reader.next(record);
    if (!more.is_ok()) {
      out.status = more.status();
      break;
    }
    if (!*more) break;
    std::string d = describe(record);
    if (!d.empty()) out.events.push_back(std::move(d));
  }
  out.stats = reader.stats();
  return out;
}

inline ReadAll read_all(const std::string& path, Reporter* reporter = nullptr) {
  auto reader = Reader::open(path, reporter);
  if (!reader.is_ok()) {
    ReadAll out;
    out.status = reader.status();
    return out;
  }
  return read_all(**reader);
}

inline WriterOptions test_options(const std::string& path) {
  WriterOptions o;
  o.path = path;
  o.flush_interval = std::chrono::milliseconds(5);
  return o;
}

}  // namespace cramq::log::testing
