#include "cramq/log/records.h"

#include <type_traits>

#include "cramq/log/format.h"
#include "cramq/log/reader.h"

namespace cramq::log {

const char* task_status_name(TaskStatus status) {
  switch (status) {
    case TaskStatus::kCreated:
      return "Created";
    case TaskStatus::kActive:
      return "Active";
    case TaskStatus::kDone:
      return "Done";
    case TaskStatus::kFailed:
      return "Failed";
    case TaskStatus::kEvaporated:
      return "Evaporated";
    case TaskStatus::kSkipped:
      return "Skipped";
  }
  return "Unknown";
}

const char* designator_type_name(DesignatorType type) {
  switch (type) {
    case DesignatorType::kObject:
      return "object";
    case DesignatorType::kLocation:
      return "location";
    case DesignatorType::kAction:
      return "action";
  }
  return "unknown";
}

std::string uuid_to_string(const Uuid& uuid) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s;
  s.reserve(36);
  for (std::size_t i = 0; i < uuid.size(); ++i) {
    if (i == 4 || i == 6 || i == 8 || i == 10) s.push_back('-');
    s.push_back(kHex[uuid[i] >> 4]);
    s.push_back(kHex[uuid[i] & 0xf]);
  }
  return s;
}

const char* record_type_name(std::size_t variant_index) {
  static constexpr const char* kNames[] = {"symbol",
                                           "term",
                                           "task_begin",
                                           "task_status",
                                           "task_end",
                                           "failure",
                                           "fluent",
                                           "designator_create",
                                           "designator_property",
                                           "designator_equate",
                                           "designator_resolve",
                                           "occasion_begin",
                                           "occasion_end",
                                           "event",
                                           "pose",
                                           "annotation"};
  static_assert(std::size(kNames) == std::variant_size_v<Record>);
  static_assert(std::variant_size_v<Record> + format::kRecordTypeOfVariantIndexOffset - 1 ==
                format::kLastKnownType);
  return variant_index < std::size(kNames) ? kNames[variant_index] : "unknown";
}

const char* record_type_name(const Record& record) {
  return record_type_name(record.index());
}

const char* integrity_name(Integrity integrity) {
  switch (integrity) {
    case Integrity::kComplete:
      return "complete";
    case Integrity::kTruncated:
      return "truncated";
    case Integrity::kDamaged:
      return "damaged";
  }
  return "unknown";
}

}  // namespace cramq::log
