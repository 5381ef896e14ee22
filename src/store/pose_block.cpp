#include "pose_block.h"

#include <bit>
#include <cstring>

namespace cramq::store {

static_assert(std::endian::native == std::endian::little, "pose blocks store doubles little-endian");

namespace {

constexpr char kFormat = 1;

void put_varint(std::uint64_t v, std::string& out) {
  while (v >= 0x80) {
    out.push_back(static_cast<char>(v | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<char>(v));
}

}  // namespace

void encode_pose_block(std::span<const PoseBlockSample> samples, std::string& out) {
  out.push_back(kFormat);
  // Differences are taken modulo 2^64, so any two int64 times round-trip.
  std::uint64_t previous = samples.empty() ? 0 : static_cast<std::uint64_t>(samples.front().t);
  for (const PoseBlockSample& s : samples) {
    const std::int64_t delta = static_cast<std::int64_t>(static_cast<std::uint64_t>(s.t) - previous);
    put_varint((static_cast<std::uint64_t>(delta) << 1) ^ static_cast<std::uint64_t>(delta >> 63), out);
    previous = static_cast<std::uint64_t>(s.t);
    unsigned char mask = 0;
    // -0.0 == 0.0 and is not stored either: it reads back as 0.0, as from a REAL column of SQLite's.
    for (std::size_t k = 0; k < s.value.size(); ++k)
      if (s.value[k] != 0.0) mask |= static_cast<unsigned char>(1u << k);
    out.push_back(static_cast<char>(mask));
    for (std::size_t k = 0; k < s.value.size(); ++k) {
      if (!(mask & (1u << k))) continue;
      char bytes[8];
      std::memcpy(bytes, &s.value[k], 8);
      out.append(bytes, 8);
    }
  }
}

Status decode_pose_block(std::string_view data, std::int64_t count, std::int64_t t_first,
                         std::vector<PoseBlockSample>& out) {
  out.clear();
  auto damaged = [](const char* what) { return Status::corruption(std::string("pose block: ") + what); };
  if (count < 1 || count > kPoseBlockSamples) return damaged("sample count out of range");
  if (data.empty() || data[0] != kFormat) return damaged("unknown format");
  std::size_t at = 1;
  std::uint64_t previous = static_cast<std::uint64_t>(t_first);
  out.resize(static_cast<std::size_t>(count));
  for (PoseBlockSample& s : out) {
    std::uint64_t zigzag = 0;
    for (int shift = 0;; shift += 7) {
      if (at >= data.size() || shift > 63) return damaged("truncated time");
      const auto byte = static_cast<unsigned char>(data[at++]);
      zigzag |= static_cast<std::uint64_t>(byte & 0x7f) << shift;
      if (!(byte & 0x80)) break;
    }
    const std::uint64_t delta = (zigzag >> 1) ^ (~(zigzag & 1) + 1);
    previous += delta;
    s.t = static_cast<std::int64_t>(previous);
    if (at >= data.size()) return damaged("truncated sample");
    const auto mask = static_cast<unsigned char>(data[at++]);
    if (mask & 0x80) return damaged("bad component mask");
    for (std::size_t k = 0; k < s.value.size(); ++k) {
      if (!(mask & (1u << k))) {
        s.value[k] = 0.0;
        continue;
      }
      if (data.size() - at < 8) return damaged("truncated component");
      std::memcpy(&s.value[k], data.data() + at, 8);
      at += 8;
    }
  }
  if (at != data.size()) return damaged("trailing bytes");
  if (out.front().t != t_first) return damaged("first time differs from t_first");
  return Status::ok();
}

}  // namespace cramq::store
