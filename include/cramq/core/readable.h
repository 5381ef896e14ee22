// Values for people to read in tables (docs/cli.md, "Readable values"): poses as `(x, y, z) yaw θ°`
// instead of seven full-precision numbers, and cells cut to a terminal's width. Machines get the full
// values (JSON, CSV); these functions are only for the table format. Pure functions, thread-safe.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace cramq {

// A pose as Term renders it: `Pose(x, y, z, qw, qx, qy, qz)`.
struct PoseNumbers {
  double x = 0, y = 0, z = 0;
  double qw = 1, qx = 0, qy = 0, qz = 0;
};

// The pose when `text` is exactly Term's rendering of one; nullopt otherwise.
std::optional<PoseNumbers> parse_pose(std::string_view text);

// The rotation about z in degrees, in (-180, 180] (the heading of a mobile base).
double yaw_degrees(const PoseNumbers& pose);

// `(1.121, 0.822, 0.000) yaw 36.3°`: the position with `precision` decimals (0..17), the yaw with one.
std::string readable_pose(const PoseNumbers& pose, int precision);

// `text` with every `Pose(...)` in it (also inside a compound term) made readable_pose.
std::string readable_poses(std::string_view text, int precision);

// Terminal columns of UTF-8 `text`: one per code point (robot logs' scripts have no wide glyphs).
std::size_t display_columns(std::string_view text);

// `text` cut to at most `width` columns, its last one `…` when anything was cut; width 0: unchanged.
std::string truncate_columns(const std::string& text, std::size_t width);

}  // namespace cramq
