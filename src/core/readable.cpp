#include "cramq/core/readable.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace cramq {
namespace {

constexpr std::string_view kPosePrefix = "Pose(";

// Parses `Pose(` n, n, n, n, n, n, n `)` starting at `text`; the length consumed, or 0.
std::size_t parse_pose_at(std::string_view text, PoseNumbers& pose) {
  if (text.substr(0, kPosePrefix.size()) != kPosePrefix) return 0;
  double numbers[7];
  std::size_t pos = kPosePrefix.size();
  const std::string copy(text.substr(0, std::min<std::size_t>(text.size(), 7 * 32 + 16)));
  for (int i = 0; i < 7; ++i) {
    if (i > 0) {
      if (copy.compare(pos, 2, ", ") != 0) return 0;
      pos += 2;
    }
    const char* start = copy.c_str() + pos;
    char* end = nullptr;
    numbers[i] = std::strtod(start, &end);
    if (end == start) return 0;
    pos += static_cast<std::size_t>(end - start);
  }
  if (pos >= copy.size() || copy[pos] != ')') return 0;
  pose = {numbers[0], numbers[1], numbers[2], numbers[3], numbers[4], numbers[5], numbers[6]};
  return pos + 1;
}

std::string fixed(double value, int precision) {
  if (value == 0.0) value = 0.0;  // no "-0.000"
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", precision, value);
  std::string s = buffer;
  // -0.000 after rounding a tiny negative number reads as a sign error.
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);
  return s;
}

}  // namespace

std::optional<PoseNumbers> parse_pose(std::string_view text) {
  PoseNumbers pose;
  const std::size_t used = parse_pose_at(text, pose);
  if (used == 0 || used != text.size()) return std::nullopt;
  return pose;
}

double yaw_degrees(const PoseNumbers& p) {
  const double siny = 2.0 * (p.qw * p.qz + p.qx * p.qy);
  const double cosy = 1.0 - 2.0 * (p.qy * p.qy + p.qz * p.qz);
  double yaw = std::atan2(siny, cosy) * 180.0 / M_PI;
  if (yaw <= -180.0) yaw += 360.0;
  return yaw;
}

std::string readable_pose(const PoseNumbers& pose, int precision) {
  precision = std::clamp(precision, 0, 17);
  return "(" + fixed(pose.x, precision) + ", " + fixed(pose.y, precision) + ", " + fixed(pose.z, precision) +
         ") yaw " + fixed(yaw_degrees(pose), 1) + "\u00b0";
}

std::string readable_poses(std::string_view text, int precision) {
  std::string out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t at = text.find(kPosePrefix, pos);
    if (at == std::string_view::npos) break;
    // `Pose(` must start a term, not end a longer name (`MyPose(`).
    const bool starts_term = at == 0 || text[at - 1] == '(' || text[at - 1] == ' ' || text[at - 1] == ',';
    PoseNumbers pose;
    const std::size_t used = starts_term ? parse_pose_at(text.substr(at), pose) : 0;
    if (used == 0) {
      out.append(text.substr(pos, at + kPosePrefix.size() - pos));
      pos = at + kPosePrefix.size();
      continue;
    }
    out.append(text.substr(pos, at - pos));
    out += readable_pose(pose, precision);
    pos = at + used;
  }
  if (pos < text.size()) out.append(text.substr(pos));
  return out;
}

std::size_t display_columns(std::string_view text) {
  std::size_t columns = 0;
  for (char c : text) columns += (static_cast<unsigned char>(c) & 0xC0) != 0x80 ? 1 : 0;
  return columns;
}

std::string truncate_columns(const std::string& text, std::size_t width) {
  if (width == 0 || display_columns(text) <= width) return text;
  std::string out;
  std::size_t columns = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const bool starts = (static_cast<unsigned char>(text[i]) & 0xC0) != 0x80;
    if (starts && ++columns == width) break;
    out += text[i];
  }
  return out + "\u2026";
}

}  // namespace cramq
