// The `poses` table that every reader queries (one row per pose sample: pose, episode, frame, t,
// t_end, x, y, z, qw, qx, qy, qz) is a virtual table over the compact blocks in `pose_blocks`
// (src/store/pose_block.h). Database::open and Database::borrow attach it; a connection opened some
// other way (a test's fixture) calls attach_pose_samples before reading or inserting poses.
//
// It answers in one seek what the compiled queries ask: a sample by its pose id; the samples of an
// episode and frame in a time range, in time order either way (`ORDER BY t DESC LIMIT 1` is the latest
// sample at or before a time). INSERT adds one sample as a block of its own (test fixtures); the
// importer writes whole blocks into pose_blocks. UPDATE and DELETE are refused: delete from
// pose_blocks.
#pragma once

#include <sqlite3.h>

#include "cramq/core/status.h"

namespace cramq::store {

Status attach_pose_samples(sqlite3* connection);

}  // namespace cramq::store
