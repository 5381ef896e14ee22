#include "cramq/log/episode_clock.h"

#include <limits>

namespace cramq::log {

namespace {

// kOpenEnd (the largest TimeNs) means "has not ended" downstream, so no conversion may produce it.
constexpr TimeNs kLatest = kOpenEnd - 1;
constexpr TimeNs kEarliest = std::numeric_limits<TimeNs>::min();

TimeNs saturating_sub(std::int64_t a, std::int64_t b) {
  std::int64_t out = 0;
  if (__builtin_sub_overflow(a, b, &out)) return b < 0 ? kLatest : kEarliest;
  return out > kLatest ? kLatest : out;
}

std::int64_t stamp_ns(std::int64_t sec, std::uint32_t nanosec) {
  std::int64_t ns = 0;
  if (__builtin_mul_overflow(sec, std::int64_t{1'000'000'000}, &ns)) return sec < 0 ? kEarliest : kLatest;
  if (__builtin_add_overflow(ns, static_cast<std::int64_t>(nanosec), &ns)) return kLatest;
  return ns;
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
  return saturating_sub(stamp_ns(sec, nanosec), stamp_origin_ns_.load(std::memory_order_relaxed));
}

void EpisodeClock::set_stamp_origin(std::int64_t sec, std::uint32_t nanosec) {
  stamp_origin_ns_.store(stamp_ns(sec, nanosec), std::memory_order_relaxed);
}

}  // namespace cramq::log
