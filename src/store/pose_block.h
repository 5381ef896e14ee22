// The storage of pose samples: consecutive samples of one frame of one episode, up to
// kPoseBlockSamples of them and about kPoseBlockBytes of encoding, in one `pose_blocks` row
// (src/store/schema.sql). A sample's pose id, the value a query binds for `p` in
// `Holds(Loc(Robot, p), t)`, is its block's id times kPoseBlockSamples plus its index in the block.
//
// Encoding of `pose_blocks.data`: one format byte (1), then per sample the zigzag varint of its time
// minus the previous sample's (the first: minus t_first, so 0), one byte whose bit k says component k
// (x, y, z, qw, qx, qy, qz) differs from the previous sample's (the first sample's: from 0.0), and those
// components as 8 little-endian bytes each. Planar poses (z, qx, qy zero) thus take at most 4 doubles,
// and what stays the same (a held object's orientation, a robot standing still) none. Values are kept
// bit for bit, but for -0.0, which reads back as 0.0 (as SQLite's REAL columns store it).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cramq/core/status.h"

namespace cramq::store {

inline constexpr std::int64_t kPoseBlockSamples = 64;
// A block is closed before its encoding passes this: four rows then fit one 4 KiB page.
inline constexpr std::size_t kPoseBlockBytes = 960;

struct PoseBlockSample {
  std::int64_t t = 0;
  std::array<double, 7> value{};  // x, y, z, qw, qx, qy, qz
};

inline std::int64_t pose_id(std::int64_t block, std::int64_t index) {
  return block * kPoseBlockSamples + index;
}

// The bytes `sample` adds to a block after `previous` (nullptr: it is the block's first).
std::size_t encoded_pose_size(const PoseBlockSample* previous, const PoseBlockSample& sample);

// Appends the encoding of `samples` (in time order) to `out`.
void encode_pose_block(std::span<const PoseBlockSample> samples, std::string& out);

// Decodes a block of `count` samples whose first sample is at `t_first` into `out` (replaced).
// Corruption when the bytes are not such a block (a damaged or foreign file).
Status decode_pose_block(std::string_view data, std::int64_t count, std::int64_t t_first,
                         std::vector<PoseBlockSample>& out);

}  // namespace cramq::store
