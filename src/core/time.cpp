#include "cramq/core/time.h"

#include <cstdio>
#include <cstdlib>

namespace cramq {

std::string format_time(TimeNs t) {
  if (t == kOpenEnd) return "inf";
  // Round to milliseconds in integer arithmetic: a double would misprint large times.
  const bool negative = t < 0;
  const std::uint64_t magnitude = negative ? 0 - static_cast<std::uint64_t>(t) : static_cast<std::uint64_t>(t);
  const std::uint64_t millis = (magnitude + 500'000) / 1'000'000;
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%s%llu.%03llus", negative ? "-" : "",
                static_cast<unsigned long long>(millis / 1000), static_cast<unsigned long long>(millis % 1000));
  return buffer;
}

}  // namespace cramq
