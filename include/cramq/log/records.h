// The events of an episode log, as the reader yields them (and as JSONL carries them).
//
// Ids inside one log: SymbolId and TermId are the log's interning ids (defined once by a SymbolDef /
// TermDef record before first use); TaskId, DesignatorId and FailureId are assigned by the Writer and
// unique within one log. 0 means "none" for every id type. Times are TimeNs since the episode start.
// The byte layout of each record is specified in docs/log-format.md.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "cramq/core/term.h"
#include "cramq/core/time.h"

namespace cramq::log {

using SymbolId = std::uint32_t;
using TermId = std::uint32_t;
using TaskId = std::uint64_t;
using DesignatorId = std::uint64_t;
using FailureId = std::uint64_t;

inline constexpr SymbolId kNoSymbol = 0;
inline constexpr TermId kNoTerm = 0;
inline constexpr TaskId kNoTask = 0;

// Numbering is part of the format: do not renumber.
// kSkipped is BehaviorTree.CPP's SKIPPED outcome (docs/btcpp.md); cramq's own logs never carry it.
enum class TaskStatus : std::uint8_t {
  kCreated = 1,
  kActive = 2,
  kDone = 3,
  kFailed = 4,
  kEvaporated = 5,
  kSkipped = 6
};
enum class DesignatorType : std::uint8_t { kObject = 1, kLocation = 2, kAction = 3 };

const char* task_status_name(TaskStatus status);        // "Created", "Active", "Done", ...
const char* designator_type_name(DesignatorType type);  // "object", "location", "action"

using Uuid = std::array<std::uint8_t, 16>;
std::string uuid_to_string(const Uuid& uuid);  // 8-4-4-4-12 lowercase hex

// File header contents.
struct EpisodeHeader {
  Uuid uuid{};
  std::int64_t wall_clock_start_ns = 0;  // Unix epoch nanoseconds
  std::uint16_t format_major = 0;
  std::uint16_t format_minor = 0;
  std::string metadata_json = "{}";  // a JSON object: name, scenario, seed, executor, ... (free form)
};

// --- interning -----------------------------------------------------------------------------------
struct SymbolDef {
  SymbolId id;
  std::string text;
};
// A term defined from earlier ids. kind decides which fields are meaningful:
// atom: symbol; integer: int_value; float: float_value; string: text; compound: symbol (functor) + args;
// designator: int_value (DesignatorId); pose: pose.
struct TermDef {
  TermId id;
  TermKind kind;
  SymbolId symbol = kNoSymbol;
  std::int64_t int_value = 0;
  double float_value = 0.0;
  std::string text;
  std::vector<TermId> args;
  Pose pose;
};

// --- the events ----------------------------------------------------------------------------------
struct TaskBegin {
  TaskId task;
  TaskId parent;  // kNoTask for a top-level task
  SymbolId name;  // routine name, e.g. "achieve", "navigate", "set-table"
  TermId goal;    // kNoTerm for a plain routine
  TimeNs t;
};
struct TaskStatusChange {
  TaskId task;
  TaskStatus status;
  TimeNs t;
};
struct TaskEnd {
  TaskId task;
  TaskStatus outcome;  // kDone, kFailed or kEvaporated
  TermId result;       // kNoTerm when the task returned nothing
  TimeNs t;
};
struct FailureAttribute {
  SymbolId name;
  TermId value;
};
struct Failure {
  FailureId failure;
  TaskId task;          // the task that raised it
  SymbolId class_name;  // "ObjectNotFound", "ManipulationFailed", ...
  std::vector<FailureAttribute> attributes;
  TimeNs t;
};
struct FluentChange {
  SymbolId fluent;
  TermId value;
  TimeNs t;
};
struct DesignatorCreate {
  DesignatorId designator;
  DesignatorType type;
  std::vector<TermId> properties;  // e.g. Type(Cup), Color(Green)
  TimeNs t;
};
struct DesignatorProperty {
  DesignatorId designator;
  TermId property;
  bool asserted;  // false: retracted
  TimeNs t;
};
struct DesignatorEquate {
  DesignatorId designator;  // the newer description
  DesignatorId previous;    // the designator it is equated with
  TimeNs t;
};
struct DesignatorResolve {
  DesignatorId designator;
  TermId value;  // an object atom, a pose term, ...
  TimeNs t;
};
struct OccasionBegin {
  TermId occasion;  // Loc(Cup1, Table), ObjectVisible(Cup1), ...
  TimeNs t;
};
struct OccasionEnd {
  TermId occasion;
  TimeNs t;
};
struct EventOccurred {
  TermId event;  // LocChange(Robot), PickUp(Cup1), ...
  TimeNs t;
};
struct PoseSample {
  SymbolId frame;  // "Robot", or an object name
  TimeNs t;
  Pose pose;
};
struct Annotation {
  SymbolId key;
  std::string text;
  TimeNs t;
};

using Record = std::variant<SymbolDef, TermDef, TaskBegin, TaskStatusChange, TaskEnd, Failure, FluentChange,
                            DesignatorCreate, DesignatorProperty, DesignatorEquate, DesignatorResolve,
                            OccasionBegin, OccasionEnd, EventOccurred, PoseSample, Annotation>;

// The JSONL / `cramq dump` name of a record's type: "symbol", "term", "task_begin", ...
const char* record_type_name(const Record& record);
// The same by Record alternative index (`Record::index()`, as counted in `ReadStats`-style tables);
// "unknown" for an index that is not a Record alternative. A static string: never freed.
const char* record_type_name(std::size_t variant_index);

}  // namespace cramq::log
