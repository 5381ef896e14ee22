#include "cramq/core/time.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>

namespace cramq {
namespace {

TEST(FormatTime, PrintsSecondsWithMilliseconds) {
  EXPECT_EQ(format_time(0), "0.000s");
  EXPECT_EQ(format_time(12'345'678'901), "12.346s");
  EXPECT_EQ(format_time(-1'500'000'000), "-1.500s");
}

TEST(FormatTime, ExtremeTimesPrintAsTheNumberTheyAre) {  // #14 item 21
  EXPECT_EQ(format_time(kOpenEnd), "9223372036.855s");
  EXPECT_EQ(format_time(std::numeric_limits<TimeNs>::min()), "-9223372036.855s");
  EXPECT_EQ(format_time(1'499'999), "0.001s");
  EXPECT_EQ(format_time(-500'000), "-0.001s");
  EXPECT_EQ(format_duration(std::numeric_limits<std::uint64_t>::max()), "18446744073.710s");
  EXPECT_EQ(format_duration(7), "0.000s");
}

// #20 item 5: wall-clock literals, `2026-12-17T14:03:07.25Z`.
constexpr WallTimeNs kDec17 = 1'797'516'187'000'000'000;  // 2026-12-17T14:03:07Z

WallTimeNs parsed(const std::string& text) {
  EXPECT_TRUE(starts_wall_time(text)) << text;
  WallTimeLiteral w = parse_wall_time(text);
  EXPECT_EQ(w.error, "") << text;
  EXPECT_EQ(w.length, text.size()) << text;
  return w.unix_ns;
}

std::string error_of(const std::string& text) {
  return parse_wall_time(text).error;
}

TEST(WallTime, IsoLiteralsReadAsNanosecondsSinceTheEpoch) {
  EXPECT_EQ(parsed("1970-01-01T00:00:00Z"), 0);
  EXPECT_EQ(parsed("2026-12-17T14:03:07Z"), kDec17);
  EXPECT_EQ(parsed("2026-12-17T14:03:07.25Z"), kDec17 + 250'000'000);
  EXPECT_EQ(parsed("2026-12-17T14:03:07.000000001Z"), kDec17 + 1);
  EXPECT_EQ(parsed("2026-12-17T14:03Z"), kDec17 - 7'000'000'000);
  EXPECT_EQ(parsed("1969-12-31T23:59:59.5Z"), -500'000'000);
  EXPECT_EQ(parsed("2028-02-29T00:00:00Z"), 1'835'395'200'000'000'000);
}

TEST(WallTime, AnOffsetIsSubtractedToGiveUtc) {
  EXPECT_EQ(parsed("2026-12-17T15:03:07+01:00"), kDec17);
  EXPECT_EQ(parsed("2026-12-17T08:33:07-05:30"), kDec17);
  EXPECT_EQ(parsed("2026-12-18T00:03:07.25+10:00"), kDec17 + 250'000'000);
}

TEST(WallTime, TheLiteralEndsWhereItsZoneEnds) {
  WallTimeLiteral w = parse_wall_time("2026-12-17T14:03:07Z, t)");
  EXPECT_EQ(w.error, "");
  EXPECT_EQ(w.length, 20u);
  EXPECT_FALSE(starts_wall_time("2026-12-17"));
  EXPECT_FALSE(starts_wall_time("2026-1-17T00:00Z"));
}

TEST(WallTime, MalformedLiteralsSayWhatIsWrongAndWhere) {
  WallTimeLiteral month = parse_wall_time("2026-13-17T14:03:07Z");
  EXPECT_EQ(month.error, "month 13 does not exist");
  EXPECT_EQ(month.error_begin, 5u);
  EXPECT_EQ(month.error_end, 7u);
  EXPECT_EQ(month.length, 20u);
  EXPECT_EQ(error_of("2026-02-30T00:00:00Z"), "2026-02-30 is not a date (that month has 28 days)");
  EXPECT_EQ(error_of("2026-12-17T25:00:00Z"), "hour 25 is out of range (00 to 23)");
  EXPECT_EQ(error_of("2026-12-17T14:60:00Z"), "minute 60 is out of range (00 to 59)");
  EXPECT_EQ(error_of("2026-12-17T14:03:60Z"), "second 60 is out of range (00 to 59)");
  EXPECT_EQ(error_of("2026-12-17T14:03:07+24:00"), "offset hour 24 is out of range (00 to 23)");
  WallTimeLiteral zone = parse_wall_time("2026-12-17T14:03:07 ");
  EXPECT_EQ(zone.error, "no time zone: end it with `Z` (UTC) or an offset such as `+01:00`");
  EXPECT_EQ(zone.length, 19u);
  EXPECT_EQ(error_of("2026-12-17T14:03:07.1234567891Z"),
            "more than 9 digits of a second's fraction (nanoseconds are the finest unit)");
  EXPECT_EQ(error_of("2026-12-17T1403Z"), "expected `:` and the minutes after the hour");
  WallTimeLiteral far = parse_wall_time("2300-01-01T00:00:00Z");
  EXPECT_EQ(far.error, "outside the wall-clock times cramq holds (1677-09-21 to 2262-04-11)");
}

TEST(WallTime, PrintsIsoUtcWithTheFractionTrimmed) {
  EXPECT_EQ(format_wall_time(0), "1970-01-01T00:00:00Z");
  EXPECT_EQ(format_wall_time(kDec17), "2026-12-17T14:03:07Z");
  EXPECT_EQ(format_wall_time(kDec17 + 250'000'000), "2026-12-17T14:03:07.25Z");
  EXPECT_EQ(format_wall_time(kDec17 + 1), "2026-12-17T14:03:07.000000001Z");
  EXPECT_EQ(format_wall_time(-500'000'000), "1969-12-31T23:59:59.5Z");
  EXPECT_EQ(format_wall_time(std::numeric_limits<WallTimeNs>::max()), "2262-04-11T23:47:16.854775807Z");
  EXPECT_EQ(format_wall_time(std::numeric_limits<WallTimeNs>::min()), "1677-09-21T00:12:43.145224192Z");
  for (WallTimeNs t : {kDec17 + 123, WallTimeNs{-1}, std::numeric_limits<WallTimeNs>::max()})
    EXPECT_EQ(parsed(format_wall_time(t)), t);
}

}  // namespace
}  // namespace cramq
