#include "value_renderer.h"

#include <cmath>

#include "cramq/core/term.h"
#include "cramq/core/time.h"

namespace cramq::datalog {

namespace {

std::string column_string(sqlite3_stmt* st, int col) {
  const unsigned char* text = sqlite3_column_text(st, col);
  if (text == nullptr) return {};
  return std::string(reinterpret_cast<const char*>(text),
                     static_cast<std::size_t>(sqlite3_column_bytes(st, col)));
}

}  // namespace

ValueRenderer::~ValueRenderer() {
  sqlite3_finalize(term_lookup_);
  sqlite3_finalize(pose_lookup_);
  sqlite3_finalize(episode_lookup_);
  sqlite3_finalize(task_lookup_);
}

sqlite3_stmt* ValueRenderer::cached(sqlite3_stmt*& st, const char* sql) {
  if (!st) sqlite3_prepare_v2(db_, sql, -1, &st, nullptr);
  return st;
}

const std::string& ValueRenderer::term_text(std::int64_t id, const SqliteTermCatalog& catalog) {
  if (const std::string* t = catalog.text(id)) return *t;
  auto it = term_texts_.find(id);
  if (it != term_texts_.end()) return it->second;
  std::string text;
  sqlite3_stmt* st = nullptr;
  if (id < 0) {
    st = cached(pose_lookup_, "SELECT x, y, z, qw, qx, qy, qz FROM poses WHERE pose = ?1");
    sqlite3_bind_int64(st, 1, -id);
    if (sqlite3_step(st) == SQLITE_ROW) {
      Pose p;
      p.position = Eigen::Vector3d(sqlite3_column_double(st, 0), sqlite3_column_double(st, 1),
                                   sqlite3_column_double(st, 2));
      p.orientation = Eigen::Quaterniond(sqlite3_column_double(st, 3), sqlite3_column_double(st, 4),
                                         sqlite3_column_double(st, 5), sqlite3_column_double(st, 6));
      text = Term::pose(p).to_string();
    } else {
      text = "Pose#" + std::to_string(-id);
    }
  } else {
    st = cached(term_lookup_, "SELECT text FROM terms WHERE term = ?1");
    sqlite3_bind_int64(st, 1, id);
    if (sqlite3_step(st) == SQLITE_ROW) {
      text = column_string(st, 0);
    } else {
      text = "Term#" + std::to_string(id);
    }
  }
  sqlite3_reset(st);
  return term_texts_.emplace(id, std::move(text)).first->second;
}

const std::string& ValueRenderer::episode_name(std::int64_t id) {
  static const std::string kNoEpisode = "-";
  if (id == 0) return kNoEpisode;
  auto it = episode_names_.find(id);
  if (it != episode_names_.end()) return it->second;
  std::string name = "Episode#" + std::to_string(id);
  sqlite3_stmt* st = cached(episode_lookup_, "SELECT name FROM episodes WHERE episode = ?1");
  sqlite3_bind_int64(st, 1, id);
  if (sqlite3_step(st) == SQLITE_ROW) name = column_string(st, 0);
  sqlite3_reset(st);
  return episode_names_.emplace(id, std::move(name)).first->second;
}

const std::string& ValueRenderer::task_text(std::int64_t id) {
  auto it = task_texts_.find(id);
  if (it != task_texts_.end()) return it->second;
  std::string text;
  if (!task_ids_) {
    sqlite3_stmt* st = cached(task_lookup_, "SELECT path FROM tasks WHERE task = ?1");
    sqlite3_bind_int64(st, 1, id);
    if (sqlite3_step(st) == SQLITE_ROW) text = column_string(st, 0);
    sqlite3_reset(st);
  }
  // Rows not written by the importer (hand-made test databases) have no path.
  if (text.empty()) text = "Task#" + std::to_string(id);
  return task_texts_.emplace(id, std::move(text)).first->second;
}

Value ValueRenderer::render(sqlite3_stmt* st, int col, Type type, const SqliteTermCatalog& catalog) {
  Value v;
  int sqltype = sqlite3_column_type(st, col);
  if (sqltype == SQLITE_NULL) return v;
  v.id = sqlite3_column_int64(st, col);
  v.number = sqlite3_column_double(st, col);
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
      if (sqltype == SQLITE_FLOAT) v.id = static_cast<std::int64_t>(std::llround(v.number));
      v.text = format_time(v.id);
      break;
    case Type::kNumber:
      v.kind = ValueKind::kNumber;
      if (sqltype == SQLITE_INTEGER) {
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
      v.text = column_string(st, col);
      break;
  }
  return v;
}

bool row_less(const std::vector<Value>& a, const std::vector<Value>& b) {
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    bool numeric =
        (a[i].kind == ValueKind::kTime || a[i].kind == ValueKind::kNumber) && a[i].kind == b[i].kind;
    if (numeric && a[i].number != b[i].number) return a[i].number < b[i].number;
    if (!numeric && a[i].text != b[i].text) return a[i].text < b[i].text;
  }
  return false;
}

}  // namespace cramq::datalog
