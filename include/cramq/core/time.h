// Time in cramq: int64 nanoseconds since the episode's start (design.md, "Values").
#pragma once

#include <cstdint>
#include <limits>
#include <string>

namespace cramq {

using TimeNs = std::int64_t;

// The end of an interval that never ended ("open to the end of time"). Stored as is in the database,
// so that `t < t_end` needs no NULL handling.
inline constexpr TimeNs kOpenEnd = std::numeric_limits<TimeNs>::max();

inline constexpr TimeNs kNanosPerMilli = 1'000'000;
inline constexpr TimeNs kNanosPerSecond = 1'000'000'000;

// Seconds with millisecond precision and an `s` suffix: 12345678901 -> "12.346s"; kOpenEnd -> "inf".
std::string format_time(TimeNs t);

}  // namespace cramq
