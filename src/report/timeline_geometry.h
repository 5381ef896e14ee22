// Small geometry shared by the timeline's SVG, its HTML page and its path map.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "cramq/report/episode.h"

namespace cramq::report {

// 1, 2 or 5 times a power of ten, the smallest at least `raw`: tick steps and scale bars.
inline double nice_step(double raw) {
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (raw <= m * power) return m * power;
  }
  return 10 * power;
}

// A tick step of 1, 2 or 5 times a power of ten seconds giving about 10 ticks over `span` seconds.
inline double tick_step_seconds(double span) {
  return nice_step(std::max(span / 10.0, 1e-3));
}

// The robot's position at t: the last path sample at or before t (the first one before it starts).
inline const PathPoint* position_at(const std::vector<PathPoint>& path, TimeNs t) {
  if (path.empty()) return nullptr;
  auto it =
      std::upper_bound(path.begin(), path.end(), t, [](TimeNs v, const PathPoint& p) { return v < p.t; });
  return it == path.begin() ? &path.front() : &*(it - 1);
}

}  // namespace cramq::report
