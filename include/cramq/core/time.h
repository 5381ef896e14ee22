// Time in cramq: int64 nanoseconds since the episode's start (design.md, "Values").
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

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

// Wall-clock time: int64 nanoseconds since the Unix epoch, UTC (an episode's `wall_start_ns`), from
// 1677-09-21T00:12:43.145224192Z to 2262-04-11T23:47:16.854775807Z.
using WallTimeNs = std::int64_t;

// ISO 8601 in UTC with the fraction of the second trimmed of trailing zeros, so that the text is exact
// and reads back as the same literal: `2026-12-17T14:03:07.25Z`, `2026-12-17T14:03:07Z`.
std::string format_wall_time(WallTimeNs unix_ns);

// An ISO 8601 date and time at the start of a text, as the query language writes it:
// `YYYY-MM-DDThh:mm[:ss[.f]]` and a zone, `Z` or an offset `+hh:mm` / `-hh:mm` (the local time minus
// the offset is UTC); the fraction has 1 to 9 digits. The calendar is std::chrono's (proleptic
// Gregorian), so 2028-02-29 is a date and 2026-02-29 is not.
struct WallTimeLiteral {
  std::size_t length = 0;                      // the characters the literal spans, also when it is malformed
  WallTimeNs unix_ns = 0;                      // when `error` is empty
  std::string error;                           // what is wrong ("month 13 does not exist"); empty when valid
  std::size_t error_begin = 0, error_end = 0;  // the part `error` is about: [begin, end) of the text
};
// True when `text` starts with `YYYY-MM-DDT` (four digits, two, two, then `T`): a text that can only
// be meant as a wall-clock time.
bool starts_wall_time(std::string_view text);
// Precondition: starts_wall_time(text).
WallTimeLiteral parse_wall_time(std::string_view text);

}  // namespace cramq
