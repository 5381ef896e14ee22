#include "pose_block.h"

#include <bit>
#include <cstring>

namespace cramq::store {

static_assert(std::endian::native == std::endian::little, "pose blocks store doubles little-endian");

namespace {

constexpr char kFormat = 1;
constexpr std::size_t kComponents = 7;

// Differences are taken modulo 2^64, so any two int64 times round-trip.
std::uint64_t zigzag_delta(std::int64_t t, std::int64_t previous) {
  const auto delta =
      static_cast<std::int64_t>(static_cast<std::uint64_t>(t) - static_cast<std::uint64_t>(previous));
  return (static_cast<std::uint64_t>(delta) << 1) ^ static_cast<std::uint64_t>(delta >> 63);
}

std::size_t varint_size(std::uint64_t v) {
  std::size_t n = 1;
  while (v >= 0x80) {
    v >>= 7;
    ++n;
  }
  return n;
}

void put_varint(std::uint64_t v, std::string& out) {
  while (v >= 0x80) {
    out.push_back(static_cast<char>(v | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<char>(v));
}

// -0.0 == 0.0: a zero is stored as 0.0, so that every zero reads back alike.
double stored(double v) {
  return v == 0.0 ? 0.0 : v;
}

unsigned changed_components(const PoseBlockSample* previous, const PoseBlockSample& s) {
  unsigned mask = 0;
  for (std::size_t k = 0; k < kComponents; ++k) {
    const double before = previous ? stored(previous->value[k]) : 0.0;
    // Bit for bit, so that a NaN repeats as it was.
    if (std::bit_cast<std::uint64_t>(stored(s.value[k])) != std::bit_cast<std::uint64_t>(before))
      mask |= 1u << k;
  }
  return mask;
}

}  // namespace

std::size_t encoded_pose_size(const PoseBlockSample* previous, const PoseBlockSample& sample) {
  return varint_size(previous ? zigzag_delta(sample.t, previous->t) : 0) + 1 +
         8 * static_cast<std::size_t>(std::popcount(changed_components(previous, sample)));
}

void encode_pose_block(std::span<const PoseBlockSample> samples, std::string& out) {
  out.push_back(kFormat);
  const PoseBlockSample* previous = nullptr;
  for (const PoseBlockSample& s : samples) {
    put_varint(previous ? zigzag_delta(s.t, previous->t) : 0, out);
    const unsigned mask = changed_components(previous, s);
    out.push_back(static_cast<char>(mask));
    for (std::size_t k = 0; k < kComponents; ++k) {
      if (!(mask & (1u << k))) continue;
      const double v = stored(s.value[k]);
      char bytes[8];
      std::memcpy(bytes, &v, 8);
      out.append(bytes, 8);
    }
    previous = &s;
  }
}

Status decode_pose_block(std::string_view data, std::int64_t count, std::int64_t t_first,
                         std::vector<PoseBlockSample>& out) {
  out.clear();
  auto damaged = [](const char* what) { return Status::corruption(std::string("pose block: ") + what); };
  if (count < 1 || count > kPoseBlockSamples) return damaged("sample count out of range");
  if (data.empty() || data[0] != kFormat) return damaged("unknown format");
  std::size_t at = 1;
  std::uint64_t time = static_cast<std::uint64_t>(t_first);
  std::array<double, kComponents> value{};
  out.resize(static_cast<std::size_t>(count));
  for (PoseBlockSample& s : out) {
    std::uint64_t zigzag = 0;
    for (int shift = 0;; shift += 7) {
      if (at >= data.size() || shift > 63) return damaged("truncated time");
      const auto byte = static_cast<unsigned char>(data[at++]);
      zigzag |= static_cast<std::uint64_t>(byte & 0x7f) << shift;
      if (!(byte & 0x80)) break;
    }
    time += (zigzag >> 1) ^ (~(zigzag & 1) + 1);
    s.t = static_cast<std::int64_t>(time);
    if (at >= data.size()) return damaged("truncated sample");
    const auto mask = static_cast<unsigned char>(data[at++]);
    if (mask & 0x80) return damaged("bad component mask");
    for (std::size_t k = 0; k < kComponents; ++k) {
      if (!(mask & (1u << k))) continue;
      if (data.size() - at < 8) return damaged("truncated component");
      std::memcpy(&value[k], data.data() + at, 8);
      at += 8;
    }
    s.value = value;
  }
  if (at != data.size()) return damaged("trailing bytes");
  if (out.front().t != t_first) return damaged("first time differs from t_first");
  return Status::ok();
}

}  // namespace cramq::store
