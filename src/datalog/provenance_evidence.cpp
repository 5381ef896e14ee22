#include "provenance_evidence.h"

#include <initializer_list>
#include <set>

namespace cramq::datalog {

namespace {

// One use of a cached statement: started with its parameters, stepped row by row, reset when done
// (SQLite keeps a statement busy until then).
class Query {
 public:
  Query(CachedStatements& statements, const char* sql, std::initializer_list<std::int64_t> params)
      : st_(statements.run(sql, params)) {}
  ~Query() {
    if (st_) st_->reset();
  }
  Query(const Query&) = delete;
  Query& operator=(const Query&) = delete;
  bool next() { return st_ && st_->step(); }
  bool null(int col) const { return st_->is_null(col); }
  std::int64_t integer(int col) const { return st_->integer(col); }
  std::string text(int col) const { return st_->text(col); }
  std::optional<std::int64_t> optional(int col) const {
    return null(col) ? std::nullopt : std::optional<std::int64_t>(integer(col));
  }

 private:
  SqlStatement* st_;
};

std::string interval(TimeNs begin, TimeNs end) {
  return "[" + format_time(begin) + ", " + (end == kOpenEnd ? std::string("end") : format_time(end)) + ")";
}

// The TaskRow columns path, goal, t_start, t_end, outcome, log_id, parent from column `first` on.
EvidenceReader::TaskRow read_task_row(const Query& q, int first) {
  EvidenceReader::TaskRow row;
  row.found = true;
  row.path = q.text(first);
  row.goal = q.optional(first + 1);
  row.t_start = q.integer(first + 2);
  row.t_end = q.optional(first + 3);
  row.outcome = q.optional(first + 4);
  row.log_id = q.integer(first + 5);
  row.parent = q.optional(first + 6);
  return row;
}

}  // namespace

std::string EvidenceReader::term_text(std::int64_t term) {
  auto it = texts_.find(term);
  if (it != texts_.end()) return it->second;
  Query q(statements_, "SELECT text FROM terms WHERE term = ?1", {term});
  return texts_[term] = q.next() ? q.text(0) : "Term#" + std::to_string(term);
}

const EvidenceReader::TaskRow& EvidenceReader::remember(std::int64_t task, TaskRow row) {
  // The path the importer stored (tasks.path), as answers, diff and timeline name the task.
  if (row.path.empty()) row.path = "Task#" + std::to_string(task);
  return tasks_.emplace(task, std::move(row)).first->second;
}

const EvidenceReader::TaskRow& EvidenceReader::task_row(std::int64_t task) {
  auto it = tasks_.find(task);
  if (it != tasks_.end()) return it->second;
  Query q(statements_,
          "SELECT path, goal, t_start, t_end, outcome, log_id, parent FROM tasks WHERE task = ?1", {task});
  return remember(task, q.next() ? read_task_row(q, 0) : TaskRow{});
}

std::string EvidenceReader::task_path(std::int64_t task) {
  return task_row(task).path;
}

Evidence EvidenceReader::task(std::int64_t task) {
  const TaskRow& row = task_row(task);
  Evidence e{"task", row.path};
  if (!row.found) return e;
  if (row.goal) e.value += "  goal " + term_text(*row.goal);
  e.value += "  " + interval(row.t_start, row.t_end.value_or(kOpenEnd));
  if (row.outcome) e.value += "  " + term_text(*row.outcome);
  e.value += "  (log task " + std::to_string(row.log_id) + ")";
  return e;
}

Evidence EvidenceReader::failure(std::int64_t failure) {
  Query q(statements_, "SELECT class, task, t FROM failures WHERE failure = ?1", {failure});
  Evidence e{"failure", "Failure#" + std::to_string(failure)};
  if (q.next())
    e.value += "  " + term_text(q.integer(0)) + " at " + format_time(q.integer(2)) + ", raised by " +
               task_path(q.integer(1));
  return e;
}

std::vector<Evidence> EvidenceReader::episode(std::int64_t episode) {
  Query q(statements_, "SELECT name, coalesce(source_file, ''), uuid FROM episodes WHERE episode = ?1",
          {episode});
  if (!q.next()) return {};
  std::vector<Evidence> out{{"episode", q.text(0) + " (" + q.text(2) + ")"}};
  if (!q.text(1).empty()) out.push_back({"log", q.text(1)});
  return out;
}

std::int64_t EvidenceReader::occasion_of(std::int64_t term) {
  auto it = occasions_.find(term);
  if (it != occasions_.end()) return it->second;
  std::int64_t inner = 0;
  {
    Query q(statements_,
            "SELECT a.arg FROM terms t JOIN term_args a ON a.term = t.term AND a.pos = 0 "
            "WHERE t.term = ?1 AND t.kind = 5 AND t.functor = 'Achieve' AND t.arity = 1",
            {term});
    if (!q.next()) return occasions_[term] = term;
    inner = q.integer(0);
  }  // the statement is reset before it is used again for the inner term
  const std::int64_t occasion = occasion_of(inner);
  return occasions_[term] = occasion;
}

std::vector<Evidence> EvidenceReader::held(std::int64_t occasion, std::int64_t episode, TimeNs from,
                                           TimeNs to) {
  const std::int64_t occ = occasion_of(occasion);
  Query q(statements_,
          "SELECT t_begin, t_end FROM occasions WHERE term = ?1 AND episode = ?2 AND t_begin < ?4 "
          "AND t_end > ?3 ORDER BY t_begin LIMIT 1",
          {occ, episode, from, to});
  if (!q.next()) return {{"occasion", term_text(occ) + ": no interval found"}};
  return {{"occasion", term_text(occ) + " held " + interval(q.integer(0), q.integer(1))}};
}

std::int64_t EvidenceReader::innermost_task_at(std::int64_t episode, TimeNs t) {
  // The latest-started task running (or ending) at t: the innermost one, whose step it was. It is
  // picked here rather than by ORDER BY t_start DESC, log_id DESC LIMIT 1 (the same row: (episode,
  // log_id) is unique), and every running task's row is kept: the walk from the innermost task to
  // its goal goes through its ancestors, which are running too.
  Query q(statements_,
          "SELECT task, path, goal, t_start, t_end, outcome, log_id, parent FROM tasks WHERE episode = ?1 "
          "AND t_start <= ?2 AND coalesce(t_end, ?3) >= ?2",
          {episode, t, kOpenEnd});
  std::int64_t task = 0;
  std::optional<std::pair<TimeNs, std::int64_t>> latest;
  while (q.next()) {
    const std::int64_t id = q.integer(0);
    auto known = tasks_.find(id);
    const TaskRow& row = known != tasks_.end() ? known->second : remember(id, read_task_row(q, 1));
    const std::pair<TimeNs, std::int64_t> key{row.t_start, row.log_id};
    if (!latest || key > *latest) {
      task = id;
      latest = key;
    }
  }
  return task;
}

std::int64_t EvidenceReader::nearest_goal_task(std::int64_t task) {
  // Up the parent links, one row each (mostly already read), instead of the closure joined with its
  // ancestors' rows and sorted by depth. task_closure is derived from these links, its depth the
  // number of links, and a cycle (a broken log) is cut where the walk first comes back.
  std::set<std::int64_t> seen{task};
  for (const TaskRow* row = &task_row(task); row->found;) {
    if (row->goal) return task;
    if (!row->parent || !seen.insert(*row->parent).second) return 0;
    task = *row->parent;
    row = &task_row(task);
  }
  return 0;
}

std::vector<Evidence> EvidenceReader::not_held(std::int64_t occasion, std::int64_t episode, TimeNs t) {
  const std::int64_t occ = occasion_of(occasion);
  const std::string name = term_text(occ);
  std::vector<Evidence> out;
  std::optional<TimeNs> ended;
  {
    // The last interval ended by t (the latest end; of equal ends the first begun, as SQLite's
    // ORDER BY t_end DESC LIMIT 1 over this scan kept it) and the first begun after t, from one pass
    // over the intervals in begin order instead of two statements.
    Query q(statements_,
            "SELECT t_begin, t_end FROM occasions WHERE term = ?1 AND episode = ?2 ORDER BY t_begin",
            {occ, episode});
    std::optional<std::pair<TimeNs, TimeNs>> last, next;
    while (q.next()) {
      const std::pair<TimeNs, TimeNs> held{q.integer(0), q.integer(1)};
      if (held.second <= t && (!last || held.second > last->second)) last = held;
      if (held.first > t && !next) next = held;
    }
    if (last) {
      ended = last->second;
      out.push_back({"last held", name + " " + interval(last->first, last->second)});
    }
    if (next) out.push_back({"next held", name + " " + interval(next->first, next->second)});
  }
  if (out.empty()) out.push_back({"never held", name + " has no interval in this episode"});
  if (ended) {
    if (const std::int64_t task = innermost_task_at(episode, *ended)) {
      out.push_back({"ended during", task_path(task) + " at " + format_time(*ended)});
      // The goal the robot was pursuing when it ended the occasion.
      if (const std::int64_t goal = nearest_goal_task(task))
        out.push_back({"pursuing", task_path(goal) + ": " + term_text(task_row(goal).goal.value_or(0))});
    }
    Query q(statements_,
            "SELECT term FROM occasions WHERE episode = ?1 AND t_begin = ?2 AND term != ?3 "
            "ORDER BY term LIMIT 4",
            {episode, *ended, occ});
    std::string began;
    while (q.next()) began += (began.empty() ? "" : ", ") + term_text(q.integer(0));
    if (!began.empty()) out.push_back({"began then", began});
  }
  return out;
}

std::vector<Evidence> EvidenceReader::occurred(std::int64_t event, std::int64_t episode, TimeNs t) {
  Query q(statements_, "SELECT count(*) FROM events WHERE term = ?1 AND episode = ?2 AND t = ?3",
          {event, episode, t});
  const std::int64_t n = q.next() ? q.integer(0) : 0;
  const std::int64_t task = innermost_task_at(episode, t);
  return {{"event", term_text(event) + (n > 0 ? " at " : " not found at ") + format_time(t) +
                        (task ? "  (during " + task_path(task) + ")" : "")}};
}

std::vector<Evidence> EvidenceReader::task_status(std::int64_t task, std::int64_t status, TimeNs t) {
  Query q(statements_,
          "SELECT t_begin, t_end FROM task_status WHERE task = ?1 AND status = ?2 AND t_begin <= ?3 "
          "AND t_end > ?3",
          {task, status, t});
  if (!q.next())
    return {{"status", task_path(task) + " was not " + term_text(status) + " at " + format_time(t)}};
  return {{"status", task_path(task) + " " + term_text(status) + " " + interval(q.integer(0), q.integer(1))}};
}

}  // namespace cramq::datalog
