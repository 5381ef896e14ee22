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

// Seconds with millisecond precision and an `s` suffix: 12345678901 -> "12.346s". Every time prints as
// the number it is, the extremes included (kOpenEnd -> "9223372036.855s"); a caller that means "never
// ended" by kOpenEnd says so itself (#14 item 21: a time at INT64_MAX printed "inf").
std::string format_time(TimeNs t);
// The same for a span between two times, which may exceed INT64_MAX (up to 2^64 - 1 ns).
std::string format_duration(std::uint64_t ns);

}  // namespace cramq
