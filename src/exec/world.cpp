#include "cramq/exec/world.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cramq::exec {
namespace {

constexpr double kDriveSpeed = 0.5;    // m/s, a PR2-like base in a kitchen
constexpr double kTurnSpeed = 0.9;     // rad/s
constexpr double kVisibleRange = 1.6;  // m from the base to the object
constexpr double kFieldOfView = 1.05;  // rad either side of the heading (about 60 degrees)
constexpr double kChairReach = 0.55;   // m: closer than this, the base touches the chair
constexpr double kSlotSpacing = 0.22;  // m between objects on one surface

double wrap_angle(double a) {
  while (a > std::numbers::pi) a -= 2 * std::numbers::pi;
  while (a < -std::numbers::pi) a += 2 * std::numbers::pi;
  return a;
}

}  // namespace

World World::kitchen() {
  World w;
  const double pi = std::numbers::pi;
  w.places_ = {
      {"Table", {{1.7, 1.0}, 0.0}, {2.5, 1.0, 0.75}, false},
      {"Counter", {{0.0, 2.2}, pi / 2}, {0.0, 3.0, 0.9}, false},
      {"Cupboard", {{-1.3, 2.5}, pi}, {-2.0, 2.5, 1.2}, false},
      {"Fridge", {{-1.7, 0.0}, pi}, {-2.5, 0.0, 0.8}, true},
      {"Sink", {{1.5, 2.4}, pi / 2}, {1.5, 3.2, 0.85}, false},
      {"Stove", {{3.0, 2.2}, pi / 2}, {3.0, 3.0, 0.9}, false},
  };
  w.from_ = w.to_ = BasePose{{0.0, 0.0}, 0.0};
  return w;
}

const Place* World::find_place(std::string_view name) const {
  for (const Place& p : places_) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

SimObject* World::find_object(std::string_view name) {
  for (SimObject& o : objects_) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

void World::put_object(SimObject& object, const Place& place, int slot) {
  // Slots alternate around the centre along the surface, across the robot's line of sight.
  const double offset = kSlotSpacing * ((slot + 1) / 2) * (slot % 2 == 0 ? 1.0 : -1.0);
  const Eigen::Vector2d across(-std::sin(place.stand.yaw), std::cos(place.stand.yaw));
  object.place = place.name;
  object.position = place.surface + Eigen::Vector3d(across.x() * offset, across.y() * offset, 0.0);
}

BasePose World::robot_at(TimeNs t) const {
  if (t <= t0_) return from_;
  if (t >= t1_) return to_;
  const double s = static_cast<double>(t - t0_) / static_cast<double>(t1_ - t0_);
  BasePose p;
  p.xy = from_.xy + s * (to_.xy - from_.xy);
  p.yaw = wrap_angle(from_.yaw + s * wrap_angle(to_.yaw - from_.yaw));
  return p;
}

void World::start_motion(const BasePose& to, TimeNs t0, TimeNs duration) {
  from_ = to_;
  to_ = to;
  t0_ = t0;
  t1_ = t0 + std::max<TimeNs>(duration, 1);
}

TimeNs World::drive_time(double distance) {
  return static_cast<TimeNs>(std::llround(distance / kDriveSpeed * 1e9));
}

TimeNs World::turn_time(double angle) {
  return static_cast<TimeNs>(std::llround(std::abs(wrap_angle(angle)) / kTurnSpeed * 1e9));
}

BasePose World::stand_pose(const Place& place, int variant) const {
  if (variant == 0) return place.stand;
  // Sideways by 0.25 m steps, alternating left and right, still facing the surface.
  const double shift = 0.25 * ((variant + 1) / 2) * (variant % 2 == 1 ? 1.0 : -1.0);
  const Eigen::Vector2d across(-std::sin(place.stand.yaw), std::cos(place.stand.yaw));
  return BasePose{place.stand.xy + shift * across, place.stand.yaw};
}

bool World::visible_from(const SimObject& object, const BasePose& robot) const {
  if (object.hidden || object.place.empty()) return false;
  const Eigen::Vector2d to_object = object.position.head<2>() - robot.xy;
  if (to_object.norm() > kVisibleRange) return false;
  const double bearing = std::atan2(to_object.y(), to_object.x());
  return std::abs(wrap_angle(bearing - robot.yaw)) <= kFieldOfView;
}

Eigen::Vector3d World::gripper_position(const BasePose& robot) {
  return Eigen::Vector3d(robot.xy.x() + 0.45 * std::cos(robot.yaw), robot.xy.y() + 0.45 * std::sin(robot.yaw),
                         0.85);
}

bool World::passes_chair(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const {
  const Eigen::Vector2d d = to - from;
  const double len2 = d.squaredNorm();
  const double s = len2 > 0 ? std::clamp((chair_ - from).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (from + s * d - chair_).norm() < kChairReach;
}

Pose World::to_pose(const BasePose& base) {
  Pose p;
  p.position = Eigen::Vector3d(base.xy.x(), base.xy.y(), 0.0);
  p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(base.yaw, Eigen::Vector3d::UnitZ()));
  return p;
}

}  // namespace cramq::exec
