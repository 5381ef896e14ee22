#include "sql_dialect.h"

namespace cramq::datalog {

std::string SqlDialect::pose_function(PoseFunction f, const std::string& p, const std::string& q) const {
  switch (f) {
    case PoseFunction::kDistance:
      return "cramq_distance(" + p + ", " + q + ")";
    case PoseFunction::kPositionX:
      return "cramq_position(" + p + ", 0)";
    case PoseFunction::kPositionY:
      return "cramq_position(" + p + ", 1)";
    case PoseFunction::kPositionZ:
      return "cramq_position(" + p + ", 2)";
    case PoseFunction::kYaw:
      return "cramq_yaw(" + p + ")";
  }
  return "NULL";
}

}  // namespace cramq::datalog
