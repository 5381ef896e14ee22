// The writer's in-memory record layout: what a producer copies into its ThreadBuffer on the hot path
// and the background thread reads back to encode the file format (record_codec.h). Not part of the
// file format; fixed-size structs so that the hot path is a handful of stores and one memcpy. A record
// of records.h that is trivially copyable is its own raw form; the structs below are for those that
// are not (a list or text follows the struct, or a Pose made of Eigen types). Internal to cramq_log.
#pragma once

#include <cstdint>
#include <type_traits>

#include "cramq/log/format.h"
#include "cramq/log/records.h"

namespace cramq::log::detail {

struct RawHeader {
  std::uint32_t type;  // format::RecordType
  std::uint32_t size;  // bytes of the whole raw record, this header included
  // Definitions interned (by any thread) when the event was handed over: the background thread writes
  // exactly these before the event, so where a definition lands depends on the event order alone, not
  // on when the background thread ran.
  std::uint64_t defs;
};

struct RawFailure {  // followed by `count` FailureAttribute
  FailureId failure;
  TaskId task;
  TimeNs t;
  SymbolId class_name;
  std::uint32_t count;
};
struct RawDesignatorCreate {  // followed by `count` TermId
  DesignatorId designator;
  TimeNs t;
  std::uint32_t count;
  std::uint8_t type;
};
struct RawPose {  // encoded as it is: the fields of PoseSample, the pose as its components
  TimeNs t;
  double pose[format::kPoseComponents];  // x y z qw qx qy qz
  SymbolId frame;
};
struct RawAnnotation {  // followed by `length` bytes of text
  TimeNs t;
  SymbolId key;
  std::uint32_t length;
};

static_assert(std::is_trivially_copyable_v<FailureAttribute> && sizeof(FailureAttribute) == 8);
static_assert(sizeof(RawHeader) == 16);
static_assert(sizeof(RawPose) == 72);

}  // namespace cramq::log::detail
