#include "cramq/core/time.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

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

}  // namespace
}  // namespace cramq
