// Evidence for explanations (provenance.h): what the stored rows behind a literal say, read with plain
// SELECTs on the schema (src/store/schema.sql): a task's path, goal, times and outcome; a failure; the
// occasion interval that made `Holds` true, or, for `not Holds(o, t)`, the nearest intervals of `o`
// before and after t and what ended the last one. Borrows the session; not thread-safe.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cached_statements.h"
#include "cramq/core/time.h"
#include "cramq/datalog/provenance.h"
#include "provenance_terms.h"

namespace cramq::datalog {

class EvidenceReader {
 public:
  // Reads through `session` (SQLite or PostgreSQL), which must outlive the reader.
  EvidenceReader(SqlSession& session, TermReader& terms) : statements_(session), terms_(terms) {}
  EvidenceReader(const EvidenceReader&) = delete;
  EvidenceReader& operator=(const EvidenceReader&) = delete;

  // `set-table/transport#2/place`: names from the top-level task down, `#k` for the k-th sibling of
  // the same name (by start time), as the tasks table orders them.
  std::string task_path(std::int64_t task);
  // One line: path, goal, start-end, outcome, and the task's id in the log.
  Evidence task(std::int64_t task);
  Evidence failure(std::int64_t failure);
  // The episode's name and the log it was imported from.
  std::vector<Evidence> episode(std::int64_t episode);
  std::string term_text(std::int64_t term);

  // Holds(occ, t) is true: the interval of `occ` (Achieve(s) read as s) that contains [from, to).
  std::vector<Evidence> held(std::int64_t occasion, std::int64_t episode, TimeNs from, TimeNs to);
  // not Holds(occ, t): the last interval of `occ` before `t` and the first after, and at the last
  // one's end the innermost running task, the goal it served (its nearest task with a goal) and the
  // occasions that began then. The schema records no cause of an occasion's end; these are what
  // was happening at that instant.
  std::vector<Evidence> not_held(std::int64_t occasion, std::int64_t episode, TimeNs t);
  std::vector<Evidence> occurred(std::int64_t event, std::int64_t episode, TimeNs t);
  std::vector<Evidence> task_status(std::int64_t task, std::int64_t status, TimeNs t);

  // The occasion an argument of Holds denotes: Achieve(s) is s.
  std::int64_t occasion_of(std::int64_t term);

  // The columns of a tasks row that the evidence shows. Read once per task: its path (of every task
  // an answer binds), its line (task()) and the walk to the nearest goal use the same row.
  struct TaskRow {
    bool found = false;
    std::string path;  // as task_path() shows it
    std::int64_t t_start = 0;
    std::int64_t log_id = 0;
    std::optional<std::int64_t> goal, t_end, outcome, parent;
  };

 private:
  const TaskRow& task_row(std::int64_t task);
  const TaskRow& remember(std::int64_t task, TaskRow row);
  std::int64_t innermost_task_at(std::int64_t episode, TimeNs t);  // 0: none
  std::int64_t nearest_goal_task(std::int64_t task);  // the task or its nearest ancestor with a goal; 0: none

  CachedStatements statements_;
  TermReader& terms_;
  // A snapshot is read-only: a task's row, a term's text and the occasion a term denotes never change.
  std::map<std::int64_t, TaskRow> tasks_;
  std::map<std::int64_t, std::string> texts_;
  std::map<std::int64_t, std::int64_t> occasions_;
};

}  // namespace cramq::datalog
