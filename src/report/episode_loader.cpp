// Reads one episode out of a cramq database into EpisodeData (include/cramq/report/episode.h).
#include <algorithm>
#include <optional>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "cramq/report/episode.h"
#include "cramq/store/database.h"
#include "cramq/store/rows.h"

namespace cramq::report {

namespace {

constexpr std::string_view kEpisodeColumns =
    "SELECT episode, uuid, name, COALESCE(scenario, ''), duration_ns, integrity, wall_start_ns, "
    "COALESCE(source_file, ''), chunks_dropped, bytes_dropped, events_dropped, COALESCE(damage, ''), events "
    "FROM episodes";

EpisodeSummary summary_of(const store::Row& r) {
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

Status load_tasks(store::Database& db, EpisodeData& data) {
  CRAMQ_RETURN_IF_ERROR(store::for_each_row(
      db,
      // A task's name as the log wrote it (`navigate`, not the quoted term text): it names bars and
      // diff paths, which are not read back as Datalog.
      "SELECT k.task, COALESCE(k.parent, 0), COALESCE(n.functor, n.text), COALESCE(g.text, ''), "
      "k.t_start, k.t_end, COALESCE(o.text, ''), COALESCE(k.path, '') FROM tasks k JOIN terms n ON n.term = "
      "k.name "
      "LEFT JOIN terms g ON g.term = k.goal LEFT JOIN terms o ON o.term = k.outcome "
      "WHERE k.episode = ? ORDER BY k.t_start, k.log_id",
      {data.info.id}, [&](const store::Row& r) {
        TaskRow t;
        t.id = r.integer(0);
        t.parent = r.integer(1);
        t.name = r.text(2);
        t.goal = r.text(3);
        t.t_start = r.integer(4);
        t.t_end = r.is_null(5) ? kOpenEnd : r.integer(5);
        t.outcome = r.text(6);
        t.path = r.text(7);
        data.tasks.push_back(std::move(t));
        return Status::ok();
      }));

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

  return store::for_each_row(db,
                             "SELECT f.failure, f.task, c.text, f.t FROM failures f "
                             "JOIN terms c ON c.term = f.class WHERE f.episode = ? ORDER BY f.t, f.log_id",
                             {data.info.id}, [&](const store::Row& r) {
                               FailureRow row{r.integer(0), r.integer(1), r.text(2), r.integer(3)};
                               auto task = index.find(row.task);
                               if (task != index.end())
                                 data.tasks[task->second].failures.push_back(data.failures.size());
                               data.failures.push_back(std::move(row));
                               return Status::ok();
                             });
}

Status load_occasions(store::Database& db, EpisodeData& data) {
  CRAMQ_RETURN_IF_ERROR(store::for_each_row(
      db,
      "SELECT t.text, o.t_begin, o.t_end FROM occasions o JOIN terms t ON t.term = o.term "
      "WHERE o.episode = ?",
      {data.info.id}, [&](const store::Row& r) {
        data.occasions.push_back({r.text(0), r.integer(1), r.integer(2)});
        return Status::ok();
      }));
  // Sorted here, byte-wise, so that the order does not depend on a PostgreSQL database's collation.
  std::sort(data.occasions.begin(), data.occasions.end(),
            [](const OccasionInterval& a, const OccasionInterval& b) {
              return std::tie(a.t_begin, a.term, a.t_end) < std::tie(b.t_begin, b.term, b.t_end);
            });
  return Status::ok();
}

Status load_robot_path(store::Database& db, const LoadOptions& options, EpisodeData& data) {
  std::vector<PathPoint> all;
  CRAMQ_RETURN_IF_ERROR(
      store::for_each_row(db,
                          "SELECT p.t, p.x, p.y FROM poses p WHERE p.episode = ? AND p.frame IN "
                          "(SELECT term FROM terms WHERE kind = 1 AND functor = 'Robot') ORDER BY p.t",
                          {data.info.id}, [&](const store::Row& r) {
                            all.push_back({r.integer(0), r.real(1), r.real(2)});
                            return Status::ok();
                          }));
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

Result<std::vector<EpisodeSummary>> list_episodes(store::Database& db) {
  std::vector<EpisodeSummary> out;
  CRAMQ_RETURN_IF_ERROR(store::for_each_row(db, std::string(kEpisodeColumns) + " ORDER BY episode", {},
                                            [&](const store::Row& r) {
                                              out.push_back(summary_of(r));
                                              return Status::ok();
                                            }));
  return out;
}

Result<EpisodeSummary> find_episode(store::Database& db, std::string_view selector) {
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

Result<EpisodeData> load_episode(store::Database& db, std::int64_t episode, const LoadOptions& options) {
  std::optional<EpisodeSummary> info;
  CRAMQ_RETURN_IF_ERROR(store::for_each_row(db, std::string(kEpisodeColumns) + " WHERE episode = ?",
                                            {episode}, [&](const store::Row& r) {
                                              info = summary_of(r);
                                              return Status::ok();
                                            }));
  if (!info) return Status::not_found("no episode with id " + std::to_string(episode));
  EpisodeData data;
  data.info = std::move(*info);
  CRAMQ_RETURN_IF_ERROR(load_tasks(db, data));
  CRAMQ_RETURN_IF_ERROR(load_occasions(db, data));
  if (options.robot_path) CRAMQ_RETURN_IF_ERROR(load_robot_path(db, options, data));
  return data;
}

}  // namespace cramq::report
