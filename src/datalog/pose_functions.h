// SQLite functions over pose values, computed with Eigen: cramq_distance(p, q), cramq_position(p, axis),
// cramq_yaw(p). A pose value is -poses.pose (a sample of a pose stream) or the id of a pose term
// (term_poses); anything else gives NULL.
#pragma once

#include <sqlite3.h>

#include "cramq/core/status.h"

namespace cramq::datalog {

// Registers the functions on `db`; they stay valid as long as the connection.
Status register_pose_functions(sqlite3* db);
// Removes them again, finalizing their statements; call before closing the connection (a connection
// with unfinalized statements never closes).
void unregister_pose_functions(sqlite3* db);

}  // namespace cramq::datalog
