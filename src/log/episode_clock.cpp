#include "cramq/log/episode_clock.h"

#include <limits>

namespace cramq::log {

namespace {

// kOpenEnd (the largest TimeNs) means "has not ended" downstream, so no conversion may produce it.
constexpr TimeNs kLatest = kOpenEnd - 1;
constexpr TimeNs kEarliest = std::numeric_limits<TimeNs>::min();

// Exact in 128 bits (a GCC/Clang extension, hence __extension__ for -Wpedantic), then clamped into what
// a TimeNs may hold.
__extension__ using Wide = __int128;

TimeNs clamped(Wide ns) {
  if (ns > kLatest) return kLatest;
  if (ns < kEarliest) return kEarliest;
  return static_cast<TimeNs>(ns);
}

TimeNs saturating_sub(std::int64_t a, std::int64_t b) {
  return clamped(static_cast<Wide>(a) - b);
}

Wide stamp_ns(std::int64_t sec, std::uint32_t nanosec) {
  return static_cast<Wide>(sec) * 1'000'000'000 + nanosec;
}

std::int64_t system_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

EpisodeClock::EpisodeClock() : EpisodeClock(std::chrono::steady_clock::now(), system_now_ns()) {}

EpisodeClock::EpisodeClock(std::chrono::steady_clock::time_point steady_origin, std::int64_t wall_origin_ns)
    : steady_origin_(steady_origin), wall_origin_ns_(wall_origin_ns), stamp_origin_ns_(wall_origin_ns) {}

EpisodeClock::EpisodeClock(const EpisodeClock& other)
    : steady_origin_(other.steady_origin_),
      wall_origin_ns_(other.wall_origin_ns_),
      stamp_origin_ns_(other.stamp_origin_ns_.load()) {}

EpisodeClock& EpisodeClock::operator=(const EpisodeClock& other) {
  steady_origin_ = other.steady_origin_;
  wall_origin_ns_ = other.wall_origin_ns_;
  stamp_origin_ns_.store(other.stamp_origin_ns_.load());
  return *this;
}

TimeNs EpisodeClock::now() const {
  return at(std::chrono::steady_clock::now());
}

TimeNs EpisodeClock::at(std::chrono::steady_clock::time_point t) const {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  const auto origin =
      std::chrono::duration_cast<std::chrono::nanoseconds>(steady_origin_.time_since_epoch()).count();
  return saturating_sub(ns, origin);
}

TimeNs EpisodeClock::at(std::chrono::system_clock::time_point t) const {
  return saturating_sub(std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count(),
                        wall_origin_ns_);
}

TimeNs EpisodeClock::at_stamp(std::int64_t sec, std::uint32_t nanosec) const {
  return clamped(stamp_ns(sec, nanosec) - stamp_origin_ns_.load(std::memory_order_relaxed));
}

void EpisodeClock::set_stamp_origin(std::int64_t sec, std::uint32_t nanosec) {
  // An origin outside what ns since the Unix epoch can hold (year 2262) is clamped there.
  stamp_origin_ns_.store(clamped(stamp_ns(sec, nanosec)), std::memory_order_relaxed);
}

}  // namespace cramq::log
