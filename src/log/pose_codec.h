// The lossless predictive coding of pose samples (docs/log-format.md, "Pose samples"): each of the 7
// components is coded as the zigzag varint of (bits - prediction) where bits is the IEEE-754 pattern
// of the double as uint64 and the prediction comes from the same frame's previous samples in the same
// chunk. Integer arithmetic modulo 2^64 keeps writer and reader bit-exact on every platform.
// Internal to cramq_log; the writer and the reader share it so they cannot drift apart.
#pragma once

#include <array>
#include <cstdint>
#include <unordered_map>

#include "cramq/log/format.h"
#include "cramq/log/records.h"

namespace cramq::log::detail {

struct PoseHistory {
  std::array<std::uint64_t, format::kPoseComponents> prev{};
  std::array<std::uint64_t, format::kPoseComponents> prev2{};
  int samples = 0;

  std::uint64_t predict(std::size_t i) const {
    if (samples == 0) return 0;
    if (samples == 1) return prev[i];
    return 2 * prev[i] - prev2[i];
  }
  void push(const std::array<std::uint64_t, format::kPoseComponents>& bits) {
    prev2 = prev;
    prev = bits;
    if (samples < 2) ++samples;
  }
};

// Per-chunk state: cleared at every chunk start so that chunks decode independently.
using PoseHistories = std::unordered_map<SymbolId, PoseHistory>;

}  // namespace cramq::log::detail
