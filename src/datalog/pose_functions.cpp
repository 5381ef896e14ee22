#include "pose_functions.h"

#include <cmath>
#include <optional>

#include <Eigen/Geometry>

namespace cramq::datalog {

namespace {

struct PoseLookup {
  sqlite3_stmt* sample = nullptr;
  sqlite3_stmt* term = nullptr;
  ~PoseLookup() {
    sqlite3_finalize(sample);
    sqlite3_finalize(term);
  }
};

std::optional<Eigen::Isometry3d> read_pose(sqlite3_context* ctx, sqlite3_value* v) {
  if (sqlite3_value_type(v) != SQLITE_INTEGER) return std::nullopt;
  auto* lookup = static_cast<PoseLookup*>(sqlite3_user_data(ctx));
  sqlite3_int64 id = sqlite3_value_int64(v);
  sqlite3_stmt* st = id < 0 ? lookup->sample : lookup->term;
  if (!st) return std::nullopt;
  sqlite3_reset(st);
  sqlite3_bind_int64(st, 1, id < 0 ? -id : id);
  std::optional<Eigen::Isometry3d> out;
  if (sqlite3_step(st) == SQLITE_ROW) {
    double c[7];
    for (int i = 0; i < 7; ++i) c[i] = sqlite3_column_double(st, i);
    Eigen::Quaterniond q(c[3], c[4], c[5], c[6]);
    if (q.norm() > 0) q.normalize();
    Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
    iso.linear() = q.toRotationMatrix();
    iso.translation() = Eigen::Vector3d(c[0], c[1], c[2]);
    out = iso;
  }
  sqlite3_reset(st);
  return out;
}

void distance_fn(sqlite3_context* ctx, int, sqlite3_value** argv) {
  auto p = read_pose(ctx, argv[0]);
  auto q = read_pose(ctx, argv[1]);
  if (!p || !q) {
    sqlite3_result_null(ctx);
    return;
  }
  sqlite3_result_double(ctx, (p->translation() - q->translation()).norm());
}

void position_fn(sqlite3_context* ctx, int, sqlite3_value** argv) {
  auto p = read_pose(ctx, argv[0]);
  int axis = sqlite3_value_int(argv[1]);
  if (!p || axis < 0 || axis > 2) {
    sqlite3_result_null(ctx);
    return;
  }
  sqlite3_result_double(ctx, p->translation()[axis]);
}

void yaw_fn(sqlite3_context* ctx, int, sqlite3_value** argv) {
  auto p = read_pose(ctx, argv[0]);
  if (!p) {
    sqlite3_result_null(ctx);
    return;
  }
  // Rotation of the x axis projected onto the ground plane.
  Eigen::Vector3d x = p->linear() * Eigen::Vector3d::UnitX();
  sqlite3_result_double(ctx, std::atan2(x.y(), x.x()));
}

void destroy(void* p) {
  delete static_cast<PoseLookup*>(p);
}

}  // namespace

Status register_pose_functions(sqlite3* db) {
  auto* lookup = new PoseLookup();  // owned by SQLite from here: freed by destroy()
  sqlite3_prepare_v2(db, "SELECT x, y, z, qw, qx, qy, qz FROM poses WHERE pose = ?1", -1, &lookup->sample,
                     nullptr);
  sqlite3_prepare_v2(db, "SELECT x, y, z, qw, qx, qy, qz FROM term_poses WHERE term = ?1", -1, &lookup->term,
                     nullptr);
  int flags = SQLITE_UTF8 | SQLITE_DETERMINISTIC;
  int rc = sqlite3_create_function_v2(db, "cramq_distance", 2, flags, lookup, distance_fn, nullptr, nullptr,
                                      destroy);
  if (rc != SQLITE_OK)
    return Status::internal(std::string("registering pose functions: ") + sqlite3_errmsg(db));
  rc = sqlite3_create_function_v2(db, "cramq_position", 2, flags, lookup, position_fn, nullptr, nullptr,
                                  nullptr);
  if (rc == SQLITE_OK)
    rc = sqlite3_create_function_v2(db, "cramq_yaw", 1, flags, lookup, yaw_fn, nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK)
    return Status::internal(std::string("registering pose functions: ") + sqlite3_errmsg(db));
  return Status::ok();
}

void unregister_pose_functions(sqlite3* db) {
  // Deleting cramq_distance runs destroy(), which owns the lookup statements; the other two share its
  // user data and go first so that nothing can call them with a freed pointer.
  sqlite3_create_function_v2(db, "cramq_position", 2, SQLITE_UTF8, nullptr, nullptr, nullptr, nullptr,
                             nullptr);
  sqlite3_create_function_v2(db, "cramq_yaw", 1, SQLITE_UTF8, nullptr, nullptr, nullptr, nullptr, nullptr);
  sqlite3_create_function_v2(db, "cramq_distance", 2, SQLITE_UTF8, nullptr, nullptr, nullptr, nullptr,
                             nullptr);
}

}  // namespace cramq::datalog
