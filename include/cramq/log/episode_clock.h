// cramq::log::EpisodeClock — episode time (TimeNs since the episode start) from the clocks executors
// have: a monotonic clock (std::chrono::steady_clock), the system clock, and ROS-style stamps
// ({sec, nanosec}, as builtin_interfaces/msg/Time carries them, wall or simulated time).
//
// Every Writer has one (Writer::clock()), started when the writer opened: steady time 0 is the moment
// of open, and system-clock time 0 is the episode's wall-clock start (EpisodeInfo). Stamps count from
// the wall-clock start too, unless set_stamp_origin() names the stamp that is time 0 (simulated time,
// which does not start at the Unix epoch's now). Thread-safe; conversions saturate instead of
// overflowing; a time before the origin is negative (the log stores it, tools sort it first).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>

#include "cramq/core/time.h"

namespace cramq::log {

class EpisodeClock {
 public:
  // Time 0 is now, on both clocks.
  EpisodeClock();
  // Time 0 is `steady_origin` on the steady clock and `wall_origin_ns` (ns since the Unix epoch) on
  // the system clock and for stamps.
  EpisodeClock(std::chrono::steady_clock::time_point steady_origin, std::int64_t wall_origin_ns);
  EpisodeClock(const EpisodeClock& other);
  EpisodeClock& operator=(const EpisodeClock& other);

  // Episode time of now, by the steady clock.
  TimeNs now() const;
  TimeNs at(std::chrono::steady_clock::time_point t) const;
  TimeNs at(std::chrono::system_clock::time_point t) const;
  // A ROS-style stamp: whole seconds and nanoseconds (0 .. 999,999,999) since the stamp clock's epoch.
  TimeNs at_stamp(std::int64_t sec, std::uint32_t nanosec) const;
  // Makes the stamp {sec, nanosec} episode time 0 for at_stamp (for simulated time).
  void set_stamp_origin(std::int64_t sec, std::uint32_t nanosec);

  std::int64_t wall_origin_ns() const { return wall_origin_ns_; }

 private:
  std::chrono::steady_clock::time_point steady_origin_;
  std::int64_t wall_origin_ns_ = 0;
  std::atomic<std::int64_t> stamp_origin_ns_{0};
};

}  // namespace cramq::log
