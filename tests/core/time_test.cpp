#include "cramq/core/time.h"

#include <gtest/gtest.h>

namespace cramq {
namespace {

TEST(FormatTime, PrintsSecondsWithMilliseconds) {
  EXPECT_EQ(format_time(0), "0.000s");
  EXPECT_EQ(format_time(12'345'678'901), "12.346s");
  EXPECT_EQ(format_time(-1'500'000'000), "-1.500s");
  EXPECT_EQ(format_time(kOpenEnd), "inf");
}

}  // namespace
}  // namespace cramq
