#include "pose_block_writer.h"

#include <algorithm>

#include "cramq/core/time.h"

namespace cramq::store {

namespace {

// Held samples over all frames before each frame's are written short of a full block: bounds the
// memory of a log with very many frames.
constexpr std::size_t kMaxPending = std::size_t{1} << 16;

// Whether a block of `count` samples taking `bytes` is closed rather than take one more of `next` bytes.
bool block_full(std::size_t count, std::size_t bytes, std::size_t next) {
  return count == static_cast<std::size_t>(kPoseBlockSamples) || bytes + next > kPoseBlockBytes;
}

}  // namespace

Status PoseBlockWriter::prepare(sqlite3* db, std::int64_t episode) {
  db_ = db;
  episode_ = episode;
  CRAMQ_RETURN_IF_ERROR(insert_.prepare(db,
                                        "INSERT INTO pose_blocks (episode, frame, t_first, t_last, t_end, "
                                        "samples, data) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)"));
  insert_.bind(1, episode);
  return Status::ok();
}

Status PoseBlockWriter::add(std::size_t slot, std::int64_t frame_term, const PoseBlockSample& sample) {
  if (slot >= frames_.size()) frames_.resize(slot + 1);
  Frame& frame = frames_[slot];
  frame.term = frame_term;
  if (frame.any && sample.t < frame.last_t) frame.unsorted = true;
  frame.any = true;
  frame.last_t = sample.t;
  std::size_t bytes = encoded_pose_size(frame.pending.empty() ? nullptr : &frame.pending.back(), sample);
  if (!frame.pending.empty() && block_full(frame.pending.size(), frame.pending_bytes, bytes)) {
    CRAMQ_RETURN_IF_ERROR(write_block(frame.term, frame.pending.data(), frame.pending.size(), sample.t));
    pending_ -= frame.pending.size();
    frame.pending.clear();
    bytes = encoded_pose_size(nullptr, sample);
    frame.pending_bytes = 0;
  }
  frame.pending.push_back(sample);
  frame.pending_bytes += bytes;
  if (++pending_ > kMaxPending) return flush_all_but_last();
  return Status::ok();
}

Status PoseBlockWriter::write_block(std::int64_t frame_term, const PoseBlockSample* samples,
                                    std::size_t count, std::int64_t t_end) {
  data_.clear();
  encode_pose_block(std::span<const PoseBlockSample>(samples, count), data_);
  insert_.bind(2, frame_term);
  insert_.bind(3, samples[0].t);
  insert_.bind(4, samples[count - 1].t);
  insert_.bind(5, t_end);
  insert_.bind(6, static_cast<std::int64_t>(count));
  insert_.bind_static_blob(7, data_);
  return insert_.run();
}

Status PoseBlockWriter::flush_all_but_last() {
  pending_ = 0;
  for (Frame& frame : frames_) {
    if (frame.pending.size() > 1) {
      const std::size_t n = frame.pending.size() - 1;
      CRAMQ_RETURN_IF_ERROR(write_block(frame.term, frame.pending.data(), n, frame.pending[n].t));
      frame.pending.erase(frame.pending.begin(), frame.pending.begin() + static_cast<std::ptrdiff_t>(n));
      frame.pending_bytes = encoded_pose_size(nullptr, frame.pending.front());
    }
    pending_ += frame.pending.size();
  }
  return Status::ok();
}

Status PoseBlockWriter::write_sorted(std::int64_t frame_term, const std::vector<PoseBlockSample>& samples) {
  std::size_t begin = 0, bytes = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::size_t size = encoded_pose_size(i > begin ? &samples[i - 1] : nullptr, samples[i]);
    if (i > begin && block_full(i - begin, bytes, size)) {
      CRAMQ_RETURN_IF_ERROR(write_block(frame_term, samples.data() + begin, i - begin, samples[i].t));
      begin = i;
      bytes = encoded_pose_size(nullptr, samples[i]);
    } else {
      bytes += size;
    }
  }
  if (begin < samples.size())
    CRAMQ_RETURN_IF_ERROR(write_block(frame_term, samples.data() + begin, samples.size() - begin, kOpenEnd));
  return Status::ok();
}

Status PoseBlockWriter::rewrite(const Frame& frame) {
  // Block ids grow in file order, and so do the samples within a block.
  Statement read;
  CRAMQ_RETURN_IF_ERROR(read.prepare(
      db_,
      "SELECT t_first, samples, data FROM pose_blocks WHERE episode = ?1 AND frame = ?2 ORDER BY block"));
  read.bind(1, episode_);
  read.bind(2, frame.term);
  std::vector<PoseBlockSample> all, block;
  while (read.next()) {
    const void* data = sqlite3_column_blob(read.get(), 2);
    const auto bytes = static_cast<std::size_t>(sqlite3_column_bytes(read.get(), 2));
    CRAMQ_RETURN_IF_ERROR(
        decode_pose_block(std::string_view(static_cast<const char*>(data), data ? bytes : 0),
                          read.column_int(1), read.column_int(0), block));
    all.insert(all.end(), block.begin(), block.end());
  }
  CRAMQ_RETURN_IF_ERROR(read.status());
  std::stable_sort(all.begin(), all.end(),
                   [](const PoseBlockSample& a, const PoseBlockSample& b) { return a.t < b.t; });
  Statement remove;
  CRAMQ_RETURN_IF_ERROR(remove.prepare(db_, "DELETE FROM pose_blocks WHERE episode = ?1 AND frame = ?2"));
  remove.bind(1, episode_);
  remove.bind(2, frame.term);
  CRAMQ_RETURN_IF_ERROR(remove.run());
  return write_sorted(frame.term, all);
}

Status PoseBlockWriter::finish(std::vector<std::size_t>& unsorted) {
  for (Frame& frame : frames_) {
    if (frame.pending.empty()) continue;
    CRAMQ_RETURN_IF_ERROR(write_block(frame.term, frame.pending.data(), frame.pending.size(), kOpenEnd));
    frame.pending.clear();
  }
  pending_ = 0;
  for (std::size_t slot = 0; slot < frames_.size(); ++slot) {
    if (!frames_[slot].unsorted) continue;
    CRAMQ_RETURN_IF_ERROR(rewrite(frames_[slot]));
    unsorted.push_back(slot);
  }
  return Status::ok();
}

}  // namespace cramq::store
