#include "cramq/prolog/export.h"

#include <cstdio>
#include <string_view>
#include <vector>

#include "cramq/prolog/syntax.h"
#include "cramq/store/database.h"
#include "cramq/store/rows.h"
#include "term_renderer.h"

namespace cramq::prolog {

namespace {

enum class Col { kInt, kTerm, kDesig, kAtom, kFloat };

struct PredicateSpec {
  const char* name;
  const char* doc;  // one line, written above the facts
  const char* sql;  // columns in argument order; ORDER BY makes the export deterministic
  std::vector<Col> cols;
};

// The predicates, in the order of design.md's table; docs/prolog-export.md mirrors this list.
const std::vector<PredicateSpec>& specs() {
  using enum Col;
  static const std::vector<PredicateSpec> kSpecs = {
      {"episode",
       "episode(E, Uuid, Name, Scenario)",
       "SELECT episode, uuid, name, coalesce(scenario, '') FROM episodes ORDER BY episode",
       {kInt, kAtom, kAtom, kAtom}},
      {"episode_duration",
       "episode_duration(E, DurationNs): time of the episode's last event",
       "SELECT episode, duration_ns FROM episodes ORDER BY episode",
       {kInt, kInt}},
      {"task",
       "task(E, Task): Task(task)",
       "SELECT episode, task FROM tasks ORDER BY episode, task",
       {kInt, kInt}},
      {"task_name",
       "task_name(E, Task, Name)",
       "SELECT episode, task, name FROM tasks ORDER BY episode, task",
       {kInt, kInt, kTerm}},
      {"task_goal",
       "task_goal(E, Task, Goal): TaskGoal(task, goal)",
       "SELECT episode, task, goal FROM tasks WHERE goal IS NOT NULL ORDER BY episode, task",
       {kInt, kInt, kTerm}},
      {"task_start",
       "task_start(E, Task, T): TaskStart(task, t)",
       "SELECT episode, task, t_start FROM tasks ORDER BY episode, task",
       {kInt, kInt, kInt}},
      {"task_end",
       "task_end(E, Task, T): TaskEnd(task, t); absent for a task that never ended",
       "SELECT episode, task, t_end FROM tasks WHERE t_end IS NOT NULL ORDER BY episode, task",
       {kInt, kInt, kInt}},
      {"subtask",
       "subtask(E, Task, Subtask): Subtask(task, subtask), direct subtasks only",
       "SELECT episode, parent, task FROM tasks WHERE parent IS NOT NULL ORDER BY episode, parent, task",
       {kInt, kInt, kInt}},
      {"top_level",
       "top_level(E, Task): TopLevel(task)",
       "SELECT episode, task FROM tasks WHERE parent IS NULL ORDER BY episode, task",
       {kInt, kInt}},
      {"task_outcome",
       "task_outcome(E, Task, Status): TaskOutcome(task, status), 'Done' | 'Failed' | 'Evaporated'",
       "SELECT episode, task, outcome FROM tasks WHERE outcome IS NOT NULL ORDER BY episode, task",
       {kInt, kInt, kTerm}},
      {"task_result",
       "task_result(E, Task, Result): TaskResult(task, result)",
       "SELECT episode, task, result FROM tasks WHERE result IS NOT NULL ORDER BY episode, task",
       {kInt, kInt, kTerm}},
      {"task_status",
       "task_status(E, Task, Status, Begin, End): the TaskStatus(task, status) occasion over [Begin, End)",
       "SELECT t.episode, s.task, s.status, s.t_begin, s.t_end FROM task_status s JOIN tasks t ON t.task = "
       "s.task "
       "ORDER BY t.episode, s.task, s.t_begin, s.status",
       {kInt, kInt, kTerm, kInt, kInt}},
      {"task_failure_description",
       "task_failure_description(E, Task, Failure): TaskFailureDescription(task, error)",
       "SELECT episode, task, failure FROM failures ORDER BY episode, task, failure",
       {kInt, kInt, kInt}},
      {"failure_class",
       "failure_class(E, Failure, Class): FailureClass(error, class)",
       "SELECT episode, failure, class FROM failures ORDER BY episode, failure",
       {kInt, kInt, kTerm}},
      {"failure_time",
       "failure_time(E, Failure, T): when the failure was raised",
       "SELECT episode, failure, t FROM failures ORDER BY episode, failure",
       {kInt, kInt, kInt}},
      {"failure_attribute",
       "failure_attribute(E, Failure, Name, Value): FailureAttribute(error, name, value)",
       "SELECT f.episode, a.failure, a.name, a.value FROM failure_attributes a JOIN failures f ON f.failure "
       "= a.failure "
       "ORDER BY f.episode, a.failure, a.name",
       {kInt, kInt, kTerm, kTerm}},
      {"fluent_value",
       "fluent_value(E, Fluent, Value, Begin, End): FluentValueAt holds for t in [Begin, End)",
       "SELECT episode, fluent, value, t_begin, t_end FROM fluents ORDER BY episode, fluent, t_begin",
       {kInt, kTerm, kTerm, kInt, kInt}},
      {"designator",
       "designator(E, Desig, Type, TCreated): Type is object | location | action",
       "SELECT episode, designator, type, t_created FROM designators ORDER BY episode, designator",
       {kInt, kDesig, kAtom, kInt}},
      {"designator_property",
       "designator_property(E, Desig, Prop, Begin, End): Prop in Desig's own description over [Begin, End)",
       "SELECT d.episode, p.designator, p.property, p.t_begin, p.t_end FROM designator_properties p "
       "JOIN designators d ON d.designator = p.designator ORDER BY d.episode, p.designator, p.t_begin, "
       "p.property",
       {kInt, kDesig, kTerm, kInt, kInt}},
      {"designator_equate",
       "designator_equate(E, Desig, Previous, T): Desig was equated to the older Previous at T",
       "SELECT d.episode, q.designator, q.previous, q.t FROM designator_equates q "
       "JOIN designators d ON d.designator = q.designator ORDER BY d.episode, q.designator, q.previous",
       {kInt, kDesig, kDesig, kInt}},
      {"designator_newest",
       "designator_newest(E, Desig, Newest, Begin, End): the newest description in Desig's equate chain over "
       "[Begin, End)",
       "SELECT d.episode, n.designator, n.newest, n.t_begin, n.t_end FROM designator_newest n "
       "JOIN designators d ON d.designator = n.designator ORDER BY d.episode, n.designator, n.t_begin",
       {kInt, kDesig, kDesig, kInt, kInt}},
      {"designator_chain",
       "designator_chain(E, Desig, Member, TFrom): DesignatorEqual(desig, member) from TFrom on",
       "SELECT d.episode, c.designator, c.member, c.t_from FROM designator_chain c "
       "JOIN designators d ON d.designator = c.designator ORDER BY d.episode, c.designator, c.member",
       {kInt, kDesig, kDesig, kInt}},
      {"designator_value",
       "designator_value(E, Desig, Value, Begin, End): DesignatorValueAt over [Begin, End)",
       "SELECT d.episode, v.designator, v.value, v.t_begin, v.t_end FROM designator_values v "
       "JOIN designators d ON d.designator = v.designator ORDER BY d.episode, v.designator, v.t_begin",
       {kInt, kDesig, kTerm, kInt, kInt}},
      {"occasion",
       "occasion(E, Occasion, Begin, End): Holds(occasion, t) for t in [Begin, End)",
       "SELECT episode, term, t_begin, t_end FROM occasions ORDER BY episode, t_begin, term",
       {kInt, kTerm, kInt, kInt}},
      {"event",
       "event(E, Event, T): Occurs(event, t)",
       "SELECT episode, term, t FROM events ORDER BY episode, t, term",
       {kInt, kTerm, kInt}},
      {"pose",
       "pose(E, Frame, T, X, Y, Z, Qw, Qx, Qy, Qz): a pose sample, holding until the frame's next sample",
       "SELECT episode, frame, t, x, y, z, qw, qx, qy, qz FROM poses ORDER BY episode, frame, t",
       {kInt, kTerm, kInt, kFloat, kFloat, kFloat, kFloat, kFloat, kFloat, kFloat}},
  };
  return kSpecs;
}

constexpr std::size_t kFlushBytes = 1 << 20;

class Output {
 public:
  explicit Output(std::ostream& out) : out_(out) { buffer_.reserve(kFlushBytes + 4096); }
  std::string& buffer() { return buffer_; }
  Status maybe_flush(bool force = false) {
    if (!force && buffer_.size() < kFlushBytes) return Status::ok();
    out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    bytes_ += static_cast<std::int64_t>(buffer_.size());
    buffer_.clear();
    if (!out_) return Status::io_error("writing the Prolog facts failed");
    return Status::ok();
  }
  std::int64_t bytes() const { return bytes_; }

 private:
  std::ostream& out_;
  std::string buffer_;
  std::int64_t bytes_ = 0;
};

Result<std::int64_t> export_predicate(store::Database& db, const PredicateSpec& spec, TermRenderer& terms,
                                      Output& out) {
  std::int64_t facts = 0;
  std::string& buf = out.buffer();
  Status written;
  Status read = store::for_each_row(db, spec.sql, {}, [&](const store::Row& row) {
    buf += spec.name;
    buf += '(';
    for (std::size_t i = 0; i < spec.cols.size(); ++i) {
      if (i) buf += ", ";
      const int col = static_cast<int>(i);
      if (row.is_null(col)) {
        return Status::corruption(std::string(spec.name) + ": argument " + std::to_string(i + 1) +
                                  " is NULL in a NOT NULL column");
      }
      switch (spec.cols[i]) {
        case Col::kInt:
          buf += std::to_string(row.integer(col));
          break;
        case Col::kFloat:
          buf += format_float(row.real(col));
          break;
        case Col::kAtom:
          buf += quote_atom(row.text(col));  // with its length: NUL bytes are escaped, not an end
          break;
        case Col::kDesig:
          buf += "desig(";
          buf += std::to_string(row.integer(col));
          buf += ')';
          break;
        case Col::kTerm: {
          Result<std::string> text = terms.render(row.integer(col));
          if (!text) return text.status().with_context(spec.name);
          buf += *text;
          break;
        }
      }
    }
    buf += ").\n";
    ++facts;
    written = out.maybe_flush();
    return written;
  });
  // A write error is the output's; a read error names the predicate.
  if (!written) return written;
  if (!read) return read.with_context(std::string("reading ") + spec.name);
  return facts;
}

}  // namespace

Result<ExportStats> export_facts(store::Database& db, std::ostream& out_stream,
                                 const ExportOptions& options) {
  // One read transaction, so that the export is a consistent snapshot even while an import runs
  // (on PostgreSQL a repeatable-read one: read committed would give each statement its own).
  CRAMQ_RETURN_IF_ERROR(
      db.exec(db.backend() == store::Backend::kPostgres ? "BEGIN ISOLATION LEVEL REPEATABLE READ" : "BEGIN"));
  struct EndRead {
    store::Database& db;
    ~EndRead() { (void)db.exec("COMMIT"); }
  } end_read{db};

  Result<TermRenderer> terms = TermRenderer::load(db);
  if (!terms) return terms.status();
  Output out(out_stream);
  out.buffer() +=
      "% Facts exported by `cramq export --prolog` (database schema version " +
      std::to_string(db.schema_version()) +
      ").\n"
      "% Every predicate has the episode as first argument; times are integer ns since the episode start;\n"
      "% intervals are [Begin, End), End = 9223372036854775807 when never ended. See docs/prolog-export.md.\n"
      ":- encoding(utf8).\n";
  ExportStats stats;
  std::vector<std::string> empty;
  for (const PredicateSpec& spec : specs()) {
    const std::string key = std::string(spec.name) + "/" + std::to_string(spec.cols.size());
    std::int64_t facts = 0;
    if (std::string_view(spec.name) != "pose" || options.include_poses) {
      out.buffer() += "\n% ";
      out.buffer() += spec.doc;
      out.buffer() += '\n';
      Result<std::int64_t> n = export_predicate(db, spec, *terms, out);
      if (!n) return n.status();
      facts = *n;
    }
    if (facts == 0) empty.push_back(key);
    stats.facts_per_predicate[key] = facts;
    stats.facts += facts;
  }
  if (!empty.empty()) {
    out.buffer() +=
        "\n% Predicates without facts in this database: calling them fails instead of raising an error.\n";
    for (const std::string& key : empty) out.buffer() += ":- dynamic(" + key + ").\n";
  }
  CRAMQ_RETURN_IF_ERROR(out.maybe_flush(true));
  out_stream.flush();
  if (!out_stream) return Status::io_error("writing the Prolog facts failed");
  stats.bytes = out.bytes();
  return stats;
}

}  // namespace cramq::prolog
