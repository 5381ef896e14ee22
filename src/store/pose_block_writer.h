// Writes one episode's pose samples into pose_blocks (src/store/pose_block.h), as the importer reads
// them: each frame's samples are kept until a block is full (64 samples, or the next would take its
// encoding past kPoseBlockBytes), and written as one row when the next sample says when the last
// stops holding. Samples of a frame come from one producer and so are in time order
// in a log; a frame whose samples are not is rewritten at finish(), sorted (samples at one instant keep
// file order: the earlier holds for no time, the later one holds).
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/store/statement.h"
#include "pose_block.h"

namespace cramq::store {

class PoseBlockWriter {
 public:
  Status prepare(sqlite3* db, std::int64_t episode);
  // A sample of the frame the log names `slot` (its symbol id), whose term is `frame_term`.
  Status add(std::size_t slot, std::int64_t frame_term, const PoseBlockSample& sample);
  // Writes every pending sample (the last of each frame holds until kOpenEnd) and rewrites the frames
  // whose samples were out of time order; `unsorted` receives their slots.
  Status finish(std::vector<std::size_t>& unsorted);

 private:
  struct Frame {
    std::int64_t term = 0;
    std::vector<PoseBlockSample> pending;
    std::size_t pending_bytes = 0;  // their encoding
    std::int64_t last_t = 0;
    bool any = false;
    bool unsorted = false;
  };
  Status write_block(std::int64_t frame_term, const PoseBlockSample* samples, std::size_t count,
                     std::int64_t t_end);
  Status write_sorted(std::int64_t frame_term, const std::vector<PoseBlockSample>& samples);
  Status flush_all_but_last();
  Status rewrite(const Frame& frame);

  sqlite3* db_ = nullptr;
  std::int64_t episode_ = 0;
  Statement insert_;
  std::vector<Frame> frames_;
  std::size_t pending_ = 0;  // samples held over all frames
  std::string data_;         // the block being encoded
};

}  // namespace cramq::store
