// World: the simulated kitchen — named places, objects with type/colour/contents and a pose, and a
// robot base that drives between standing poses with realistic durations.
//
// Geometry uses Eigen; the robot moves in the plane (x, y, yaw). Motion is one segment at a time: the
// executor starts a segment at a time and the pose at any instant inside it is interpolated, so the
// pose stream can be sampled at any rate without simulating each sample. Not thread-safe.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "cramq/core/term.h"
#include "cramq/core/time.h"

namespace cramq::exec {

// A planar robot pose: x, y (metres), yaw (radians).
struct BasePose {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double yaw = 0.0;
};

struct Place {
  std::string name;         // atom: Table, Counter, Cupboard, Fridge, Sink, Stove
  BasePose stand;           // where the robot stands to work at it
  Eigen::Vector3d surface;  // centre of the surface (or shelf) objects stand on
  bool container = false;   // has a door to open before putting something in (the fridge)
};

struct SimObject {
  std::string name;      // atom: Cup1, Plate1, Butter1, ...
  std::string type;      // Cup, Plate, Butter, ...
  std::string color;     // Green, White, ...
  std::string contents;  // Liquid, ... or empty
  std::string place;     // where it is; empty while in the gripper
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  bool hidden = false;  // occluded: perception never sees it
};

class World {
 public:
  // The fixed kitchen layout with no objects; the robot stands at the door, at no place.
  static World kitchen();

  const std::vector<Place>& places() const { return places_; }
  const Place* find_place(std::string_view name) const;
  std::vector<SimObject>& objects() { return objects_; }
  const std::vector<SimObject>& objects() const { return objects_; }
  SimObject* find_object(std::string_view name);
  // Puts `object` on the surface of `place`, at slot `slot` (slots are spread along the surface).
  void put_object(SimObject& object, const Place& place, int slot);

  // The robot's pose at `t` within the current motion segment (before it: the start, after it: the end).
  BasePose robot_at(TimeNs t) const;
  // Where the robot is (or will be) when the current segment ends.
  const BasePose& robot_target() const { return to_; }
  // Starts a motion from the current target to `to` at `t0`, taking `duration`.
  void start_motion(const BasePose& to, TimeNs t0, TimeNs duration);
  // Duration of driving straight over `distance` metres / turning by `angle` radians.
  static TimeNs drive_time(double distance);
  static TimeNs turn_time(double angle);

  // A standing pose at `place`: variant 0 is the usual one, others are shifted sideways (for retries).
  BasePose stand_pose(const Place& place, int variant) const;
  // Whether the robot standing at `robot` can see `object`: within range and field of view, not hidden.
  bool visible_from(const SimObject& object, const BasePose& robot) const;
  // The pose of an object held in the gripper when the robot is at `robot`.
  static Eigen::Vector3d gripper_position(const BasePose& robot);

  // Whether a straight drive from `from` to `to` passes within reach of the chair.
  bool passes_chair(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const;

  static Pose to_pose(const BasePose& base);

 private:
  std::vector<Place> places_;
  std::vector<SimObject> objects_;
  Eigen::Vector2d chair_ = Eigen::Vector2d(1.0, 1.3);
  BasePose from_, to_;
  TimeNs t0_ = 0, t1_ = 0;
};

}  // namespace cramq::exec
