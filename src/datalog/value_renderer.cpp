#include "value_renderer.h"

#include <cmath>

#include "cramq/core/term.h"
#include "cramq/core/time.h"

namespace cramq::datalog {

SqlStatement* ValueRenderer::lookup(std::unique_ptr<SqlStatement>& st, const std::string& sql,
                                    std::int64_t id) {
  if (!st) {
    auto prepared = session_.prepare(sql + session_.dialect().param(1));
    if (!prepared) return nullptr;
    st = std::move(*prepared);
  }
  std::vector<SqlParam> params(1);
  params[0].i = id;
  if (!st->start(params) || !st->step()) return nullptr;
  return st.get();
}

const std::string& ValueRenderer::term_text(std::int64_t id, const DatabaseTermCatalog& catalog) {
  if (const std::string* t = catalog.text(id)) return *t;
  auto it = term_texts_.find(id);
  if (it != term_texts_.end()) return it->second;
  std::string text;
  if (id < 0) {
    if (SqlStatement* st =
            lookup(pose_lookup_, "SELECT x, y, z, qw, qx, qy, qz FROM poses WHERE pose = ", -id)) {
      Pose p;
      p.position = Eigen::Vector3d(st->real(0), st->real(1), st->real(2));
      p.orientation = Eigen::Quaterniond(st->real(3), st->real(4), st->real(5), st->real(6));
      text = Term::pose(p).to_string();
      st->reset();
    } else {
      text = "Pose#" + std::to_string(-id);
    }
  } else {
    if (SqlStatement* st = lookup(term_lookup_, "SELECT text FROM terms WHERE term = ", id)) {
      text = st->text(0);
      st->reset();
    } else {
      text = "Term#" + std::to_string(id);
    }
  }
  return term_texts_.emplace(id, std::move(text)).first->second;
}

const std::string& ValueRenderer::episode_name(std::int64_t id) {
  static const std::string kNoEpisode = "-";
  if (id == 0) return kNoEpisode;
  auto it = episode_names_.find(id);
  if (it != episode_names_.end()) return it->second;
  std::string name = "Episode#" + std::to_string(id);
  if (SqlStatement* st = lookup(episode_lookup_, "SELECT name FROM episodes WHERE episode = ", id)) {
    name = st->text(0);
    st->reset();
  }
  return episode_names_.emplace(id, std::move(name)).first->second;
}

const std::string& ValueRenderer::task_text(std::int64_t id) {
  auto it = task_texts_.find(id);
  if (it != task_texts_.end()) return it->second;
  std::string text;
  if (!task_ids_) {
    if (SqlStatement* st = lookup(task_lookup_, "SELECT path FROM tasks WHERE task = ", id)) {
      text = st->text(0);
      st->reset();
    }
  }
  // Rows not written by the importer (hand-made test databases) have no path.
  if (text.empty()) text = "Task#" + std::to_string(id);
  return task_texts_.emplace(id, std::move(text)).first->second;
}

Result<Value> ValueRenderer::render(const SqlStatement& row, int col, Type type,
                                    const DatabaseTermCatalog& catalog) {
  Value v;
  if (row.is_null(col)) return v;
  const bool integer = row.is_integer(col);
  v.number = row.real(col);
  // 2^63: the first double past int64's range (a cast of a double beyond it is undefined).
  constexpr double kInt64Limit = 9223372036854775808.0;
  const bool in_range = v.number >= -kInt64Limit && v.number < kInt64Limit;
  if (!integer && !in_range && (type == Type::kTime || type == Type::kWallTime)) {
    return Status::internal("a time beyond the range of 64-bit nanoseconds (" + format_float(v.number) +
                            " ns): integer overflow in the query's time arithmetic");
  }
  v.id = integer ? row.integer(col) : in_range ? static_cast<std::int64_t>(v.number) : 0;
  switch (type) {
    case Type::kEpisode:
      v.kind = ValueKind::kEpisode;
      v.text = episode_name(v.id);
      break;
    case Type::kTerm:
    case Type::kUnknown:
      v.kind = v.id < 0 ? ValueKind::kPose : ValueKind::kTerm;
      v.text = term_text(v.id, catalog);
      break;
    case Type::kTime:
      v.kind = ValueKind::kTime;
      if (!integer) v.id = static_cast<std::int64_t>(std::round(v.number));
      v.text = format_time(v.id);
      break;
    case Type::kWallTime:
      v.kind = ValueKind::kWallTime;
      if (!integer) v.id = static_cast<std::int64_t>(std::round(v.number));
      v.text = format_wall_time(v.id);
      break;
    case Type::kNumber:
      v.kind = ValueKind::kNumber;
      if (integer) {
        v.text = std::to_string(v.id);
      } else {
        v.text = format_float(v.number);
      }
      break;
    case Type::kTask:
      v.kind = ValueKind::kTask;
      v.text = task_text(v.id);
      break;
    case Type::kFailure:
      v.kind = ValueKind::kFailure;
      v.text = "Failure#" + std::to_string(v.id);
      break;
    case Type::kString:
      v.kind = ValueKind::kString;
      v.text = row.text(col);
      break;
  }
  return v;
}
bool row_less(const std::vector<Value>& a, const std::vector<Value>& b) {
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    bool numeric = (a[i].kind == ValueKind::kTime || a[i].kind == ValueKind::kNumber ||
                    a[i].kind == ValueKind::kWallTime) &&
                   a[i].kind == b[i].kind;
    // Times by their integer: two wall-clock times 100 ns apart are one double.
    if (numeric && a[i].kind != ValueKind::kNumber && a[i].id != b[i].id) return a[i].id < b[i].id;
    if (numeric && a[i].number != b[i].number) return a[i].number < b[i].number;
    if (!numeric && a[i].text != b[i].text) return a[i].text < b[i].text;
  }
  return false;
}

}  // namespace cramq::datalog
