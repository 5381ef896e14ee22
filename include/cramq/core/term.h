// Term: the value type of cramq (design.md, "Values").
//
// A term is an atom (`Cup1`), an integer, a float, a string, a compound `F(a1, ..., an)`, a reference to
// a designator, or a pose. Terms are plain values: copying copies the tree. Hash-consing (each distinct
// term stored once) happens where terms are stored, in the log writer and in the database, not here.
// Not thread-safe to mutate; safe to read from many threads.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

namespace cramq {

// Numbering is part of the log format and of the database schema: do not renumber.
enum class TermKind : std::uint8_t {
  kAtom = 1,
  kInteger = 2,
  kFloat = 3,
  kString = 4,
  kCompound = 5,
  kDesignator = 6,  // a reference to a designator by its id (per log, or per database after import)
  kPose = 7,
};

const char* term_kind_name(TermKind kind);

// A rigid 3-D transform: position and unit quaternion. Kept as the 7 numbers the log stores, with
// conversions to and from Eigen::Isometry3d.
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  static Pose from_isometry(const Eigen::Isometry3d& iso);
  Eigen::Isometry3d to_isometry() const;
  bool operator==(const Pose& other) const;
};

class Term {
 public:
  Term() = default;  // the atom with an empty name; only useful as a placeholder

  static Term atom(std::string_view name);
  static Term integer(std::int64_t value);
  static Term real(double value);
  static Term string(std::string_view value);
  static Term compound(std::string_view functor, std::vector<Term> args);
  static Term designator(std::uint64_t id);
  static Term pose(const Pose& pose);

  TermKind kind() const { return kind_; }
  // Atom name, compound functor, or string contents.
  const std::string& name() const { return name_; }
  std::int64_t int_value() const { return int_; }  // kInteger; also the id for kDesignator
  std::uint64_t designator_id() const { return static_cast<std::uint64_t>(int_); }
  double float_value() const { return float_; }
  const std::vector<Term>& args() const { return args_; }
  std::size_t arity() const { return args_.size(); }
  const Pose& pose_value() const { return pose_; }

  // The paper's notation: `Achieve(ObjectInHand(Cup1))`, `"a string"`, `3`, `2.5`, `Desig#12`,
  // `Pose(1.2, 0.5, 0, 1, 0, 0, 0)` (x, y, z, qw, qx, qy, qz). Floats print with the shortest
  // representation that reads back to the same double, and always with a `.` or exponent.
  std::string to_string() const;

  bool operator==(const Term& other) const;
  bool operator!=(const Term& other) const { return !(*this == other); }

 private:
  TermKind kind_ = TermKind::kAtom;
  std::string name_;
  std::int64_t int_ = 0;
  double float_ = 0.0;
  std::vector<Term> args_;
  Pose pose_;
};

// Renders a double the way Term::to_string does.
std::string format_float(double value);
// Renders a string as a double-quoted literal with \" \\ \n \t escapes.
std::string quote_string(std::string_view value);

}  // namespace cramq
