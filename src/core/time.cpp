#include "cramq/core/time.h"

#include <cstdio>
#include <cstdlib>

namespace cramq {
namespace {

std::string format_seconds(bool negative, std::uint64_t magnitude) {
  // Round to milliseconds in integer arithmetic: a double would misprint large times. Rounding by
  // remainder, not by adding half a millisecond first, which would overflow near 2^64.
  const std::uint64_t millis = magnitude / 1'000'000 + (magnitude % 1'000'000 >= 500'000 ? 1 : 0);
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%s%llu.%03llus", negative ? "-" : "",
                static_cast<unsigned long long>(millis / 1000),
                static_cast<unsigned long long>(millis % 1000));
  return buffer;
}

}  // namespace

std::string format_time(TimeNs t) {
  const bool negative = t < 0;
  return format_seconds(negative,
                        negative ? 0 - static_cast<std::uint64_t>(t) : static_cast<std::uint64_t>(t));
}

std::string format_duration(std::uint64_t ns) {
  return format_seconds(false, ns);
}

}  // namespace cramq
