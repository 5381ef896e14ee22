// Reads one episode out of a cramq database into EpisodeData (include/cramq/report/episode.h).
#include <algorithm>
#include <cstdlib>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "cramq/report/episode.h"
#include "cramq/store/database.h"
#include "cramq/store/statement.h"

namespace cramq::report {

using store::Statement;
namespace {

constexpr std::string_view kEpisodeColumns =
    "SELECT episode, uuid, name, COALESCE(scenario, ''), duration_ns, integrity, wall_start_ns, "
    "COALESCE(source_file, ''), chunks_dropped, bytes_dropped, events_dropped, COALESCE(damage, ''), events "
    "FROM episodes";

// An `episodes` row of kEpisodeColumns as an EpisodeSummary, from any row with integer(i) and
// text(i): an SQLite statement's or PostgreSQL's text row.
template <typename Row>
EpisodeSummary summary_of(const Row& r) {
  EpisodeSummary e;
  e.id = r.integer(0);
  e.uuid = r.text(1);
  e.name = r.text(2);
  e.scenario = r.text(3);
  e.duration = r.integer(4);
  e.integrity = r.text(5);
  e.wall_start_ns = r.integer(6);
  e.source_file = r.text(7);
  e.chunks_dropped = r.integer(8);
  e.bytes_dropped = r.integer(9);
  e.events_dropped = r.integer(10);
  e.damage = r.text(11);
  e.events = r.integer(12);
  return e;
}

struct StatementRow {
  const Statement& s;
  std::int64_t integer(int i) const { return s.column_int(i); }
  std::string text(int i) const { return s.column_text(i); }
};

struct TextRow {
  const std::vector<std::optional<std::string>>& r;
  std::int64_t integer(int i) const {
    const auto& v = r[static_cast<std::size_t>(i)];
    return v ? std::strtoll(v->c_str(), nullptr, 10) : 0;
  }
  std::string text(int i) const { return r[static_cast<std::size_t>(i)].value_or(""); }
};

EpisodeSummary read_summary(const Statement& s) {
  return summary_of(StatementRow{s});
}

Status load_tasks(sqlite3* db, EpisodeData& data) {
  auto stmt = Statement::make(
      db,
      // A task's name as the log wrote it (`navigate`, not the quoted term text): it names bars and
      // diff paths, which are not read back as Datalog.
      "SELECT k.task, COALESCE(k.parent, 0), COALESCE(n.functor, n.text), COALESCE(g.text, ''), "
      "k.t_start, k.t_end, COALESCE(o.text, ''), COALESCE(k.path, '') FROM tasks k JOIN terms n ON n.term = "
      "k.name "
      "LEFT JOIN terms g ON g.term = k.goal LEFT JOIN terms o ON o.term = k.outcome "
      "WHERE k.episode = ? ORDER BY k.t_start, k.log_id");
  if (!stmt) return stmt.status();
  Statement& s = *stmt;
  s.bind(1, data.info.id);
  while (s.next()) {
    TaskRow t;
    t.id = s.column_int(0);
    t.parent = s.column_int(1);
    t.name = s.column_text(2);
    t.goal = s.column_text(3);
    t.t_start = s.column_int(4);
    t.t_end = s.column_is_null(5) ? kOpenEnd : s.column_int(5);
    t.outcome = s.column_text(6);
    t.path = s.column_text(7);
    data.tasks.push_back(std::move(t));
  }
  CRAMQ_RETURN_IF_ERROR(s.status());

  std::unordered_map<std::int64_t, std::size_t> index;
  for (std::size_t i = 0; i < data.tasks.size(); ++i) index.emplace(data.tasks[i].id, i);
  // Tasks are in start order, so children lists come out in start order too.
  for (std::size_t i = 0; i < data.tasks.size(); ++i) {
    auto parent = index.find(data.tasks[i].parent);
    if (data.tasks[i].parent == 0 || parent == index.end()) {
      // A parent outside the episode would be a broken import; treating the task as top level keeps it
      // visible instead of dropping it.
      data.tasks[i].parent = 0;
      data.roots.push_back(i);
    } else {
      data.tasks[parent->second].children.push_back(i);
    }
  }
  // Depths by walking down from the roots; iterative so that deep trees cannot overflow the stack.
  std::vector<std::size_t> stack(data.roots.rbegin(), data.roots.rend());
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    for (std::size_t c : data.tasks[i].children) {
      data.tasks[c].depth = data.tasks[i].depth + 1;
      stack.push_back(c);
    }
  }

  auto failures =
      Statement::make(db,
                      "SELECT f.failure, f.task, c.text, f.t FROM failures f "
                      "JOIN terms c ON c.term = f.class WHERE f.episode = ? ORDER BY f.t, f.log_id");
  if (!failures) return failures.status();
  Statement& f = *failures;
  f.bind(1, data.info.id);
  while (f.next()) {
    FailureRow row{f.column_int(0), f.column_int(1), f.column_text(2), f.column_int(3)};
    auto task = index.find(row.task);
    if (task != index.end()) data.tasks[task->second].failures.push_back(data.failures.size());
    data.failures.push_back(std::move(row));
  }
  return f.status();
}

Status load_occasions(sqlite3* db, EpisodeData& data) {
  auto stmt =
      Statement::make(db,
                      "SELECT t.text, o.t_begin, o.t_end FROM occasions o JOIN terms t ON t.term = o.term "
                      "WHERE o.episode = ? ORDER BY o.t_begin, t.text");
  if (!stmt) return stmt.status();
  Statement& s = *stmt;
  s.bind(1, data.info.id);
  while (s.next()) data.occasions.push_back({s.column_text(0), s.column_int(1), s.column_int(2)});
  return s.status();
}

Status load_robot_path(sqlite3* db, const LoadOptions& options, EpisodeData& data) {
  auto stmt = Statement::make(db,
                              "SELECT p.t, p.x, p.y FROM poses p WHERE p.episode = ? AND p.frame IN "
                              "(SELECT term FROM terms WHERE kind = 1 AND functor = 'Robot') ORDER BY p.t");
  if (!stmt) return stmt.status();
  Statement& s = *stmt;
  s.bind(1, data.info.id);
  std::vector<PathPoint> all;
  while (s.next()) all.push_back({s.column_int(0), s.column_double(1), s.column_double(2)});
  CRAMQ_RETURN_IF_ERROR(s.status());
  const std::size_t limit = std::max<std::size_t>(options.max_path_points, 2);
  if (all.size() <= limit) {
    data.robot_path = std::move(all);
    return Status::ok();
  }
  // Even spacing by index: poses come at a fixed rate, so this is even spacing in time.
  data.robot_path.reserve(limit);
  for (std::size_t k = 0; k < limit; ++k) data.robot_path.push_back(all[k * (all.size() - 1) / (limit - 1)]);
  return Status::ok();
}

}  // namespace

std::vector<std::string> EpisodeData::occasions_at_end() const {
  std::vector<std::string> out;
  for (const OccasionInterval& o : occasions) {
    if (o.t_end == kOpenEnd || (o.t_begin <= info.duration && info.duration < o.t_end)) out.push_back(o.term);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

Result<std::vector<EpisodeSummary>> list_episodes(sqlite3* db) {
  auto stmt = Statement::make(db, std::string(kEpisodeColumns) + " ORDER BY episode");
  if (!stmt) return stmt.status();
  std::vector<EpisodeSummary> out;
  while (stmt->next()) out.push_back(read_summary(*stmt));
  CRAMQ_RETURN_IF_ERROR(stmt->status());
  return out;
}

Result<std::vector<EpisodeSummary>> list_episodes(store::Database& db) {
  if (db.handle() != nullptr) return list_episodes(db.handle());
  auto rows = db.text_rows(std::string(kEpisodeColumns) + " ORDER BY episode");
  if (!rows) return rows.status();
  std::vector<EpisodeSummary> out;
  for (const auto& r : *rows) {
    if (r.size() < 13) return Status::internal("episodes: expected 13 columns");
    out.push_back(summary_of(TextRow{r}));
  }
  return out;
}

Result<EpisodeSummary> find_episode(sqlite3* db, std::string_view selector) {
  auto all = list_episodes(db);
  if (!all) return all.status();
  std::vector<const EpisodeSummary*> by_uuid, by_prefix, by_name;
  for (const EpisodeSummary& e : *all) {
    if (e.uuid == selector) by_uuid.push_back(&e);
    if (selector.size() >= 4 && e.uuid.starts_with(selector)) by_prefix.push_back(&e);
    if (e.name == selector) by_name.push_back(&e);
  }
  if (!by_uuid.empty()) return *by_uuid.front();
  for (const auto* candidates : {&by_name, &by_prefix}) {
    if (candidates->size() == 1) return *candidates->front();
    if (candidates->size() > 1) {
      std::string message = "episode '" + std::string(selector) + "' is ambiguous (" +
                            std::to_string(candidates->size()) + " episodes):";
      for (const EpisodeSummary* e : *candidates) message += " " + e->uuid;
      return Status::invalid_argument(message + "; give a UUID");
    }
  }
  return Status::not_found("no episode '" + std::string(selector) + "' in the database (" +
                           std::to_string(all->size()) + " episodes)");
}

Result<EpisodeData> load_episode(sqlite3* db, std::int64_t episode, const LoadOptions& options) {
  auto stmt = Statement::make(db, std::string(kEpisodeColumns) + " WHERE episode = ?");
  if (!stmt) return stmt.status();
  stmt->bind(1, episode);
  if (!stmt->next()) {
    CRAMQ_RETURN_IF_ERROR(stmt->status());
    return Status::not_found("no episode with id " + std::to_string(episode));
  }
  EpisodeData data;
  data.info = read_summary(*stmt);
  CRAMQ_RETURN_IF_ERROR(load_tasks(db, data));
  CRAMQ_RETURN_IF_ERROR(load_occasions(db, data));
  if (options.robot_path) CRAMQ_RETURN_IF_ERROR(load_robot_path(db, options, data));
  return data;
}

}  // namespace cramq::report
