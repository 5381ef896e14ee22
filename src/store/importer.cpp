#include "cramq/store/importer.h"

#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <map>
#include <optional>
#include <unordered_map>
#include <utility>

#include <nlohmann/json.hpp>

#include "cramq/store/statement.h"
#include "derived.h"
#include "pose_block_writer.h"
#include "postgres/import.h"
#include "term_interner.h"

namespace cramq::store {

namespace {

// How often (in event records) the progress callback runs.
constexpr std::uint64_t kProgressEvery = 1 << 18;
// Keep the first few damage reports verbatim; the rest are counted.
constexpr std::size_t kMaxReportLines = 5;
class CollectingReporter : public log::Reporter {
 public:
  void corruption(std::uint64_t offset, std::uint64_t bytes, const std::string& reason) override {
    // The reader's reasons usually carry the offset already.
    std::string where =
        reason.find("byte ") == std::string::npos ? "byte " + std::to_string(offset) + ": " : "";
    add(where + reason + " (" + std::to_string(bytes) + " bytes skipped)");
  }
  void truncated(std::uint64_t offset, const std::string& reason) override {
    std::string where =
        reason.find("byte ") == std::string::npos ? "byte " + std::to_string(offset) + ": " : "";
    add(where + reason);
  }
  const std::vector<std::string>& lines() const { return lines_; }
  std::uint64_t dropped_lines() const { return dropped_; }

 private:
  void add(std::string line) {
    if (lines_.size() < kMaxReportLines) {
      lines_.push_back(std::move(line));
    } else {
      ++dropped_;
    }
  }
  std::vector<std::string> lines_;
  std::uint64_t dropped_ = 0;
};

std::string now_iso8601() {
  std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

// "path: message" unless the message already names the path.
Status in_file(const Status& status, const std::string& path) {
  if (status.message().rfind(path, 0) == 0) return status;
  return status.with_context(path);
}

struct TaskRecord {
  std::uint64_t log_id = 0;
  std::uint64_t parent_log_id = 0;
  std::int64_t name = 0;
  std::string name_text;  // the name's atom, for the task's path
  std::optional<std::int64_t> goal;
  TimeNs t_start = 0;
  bool ended = false;
  TimeNs t_end = 0;
  std::int64_t outcome = 0;
  std::optional<std::int64_t> result;
  std::vector<Change> statuses;
};

struct FailureRecord {
  std::uint64_t log_id = 0;
  std::uint64_t task_log_id = 0;
  std::int64_t class_term = 0;
  std::vector<std::pair<std::int64_t, std::int64_t>> attributes;  // (name atom, value term)
  TimeNs t = 0;
};

struct DesignatorRecord {
  std::uint64_t log_id = 0;
  const char* type = "object";
  TimeNs t_created = 0;
  std::vector<std::int64_t> properties;
};

struct DesignatorEvent {
  std::uint64_t designator = 0;  // log id
  std::uint64_t other = 0;       // log id (equates)
  std::int64_t term = 0;         // property or value
  bool asserted = true;
  TimeNs t = 0;
};

// Counted problems of one kind, reported as one warning line.
struct Problem {
  std::uint64_t count = 0;
  std::string example;
};

// One log into the database, inside one transaction. Events that only need their ids translated
// (poses, events, annotations: the bulk of a log) are written as they are read; everything whose rows
// depend on later records (intervals, parents, chains) is kept in memory and written at the end.
class EpisodeImport {
 public:
  EpisodeImport(Database& db, const std::string& path, const ImportOptions& options,
                source::EpisodeSource& source, std::size_t index)
      : db_(db), path_(path), options_(options), source_(source), index_(index) {}

  Result<ImportOutcome> run();

  // Record handlers, dispatched by std::visit.
  Status handle(const log::SymbolDef&) { return Status::ok(); }
  Status handle(const log::TermDef& def);
  Status handle(const log::TaskBegin& r);
  Status handle(const log::TaskStatusChange& r);
  Status handle(const log::TaskEnd& r);
  Status handle(const log::Failure& r);
  Status handle(const log::FluentChange& r);
  Status handle(const log::DesignatorCreate& r);
  Status handle(const log::DesignatorProperty& r);
  Status handle(const log::DesignatorEquate& r);
  Status handle(const log::DesignatorResolve& r);
  Status handle(const log::OccasionBegin& r);
  Status handle(const log::OccasionEnd& r);
  Status handle(const log::EventOccurred& r);
  Status handle(const log::PoseSample& r);
  Status handle(const log::Annotation& r);

 private:
  Status begin_transaction();
  Status prepare_statements();
  Status delete_episode(std::int64_t episode);
  Result<std::int64_t> next_id(const char* sql);
  Status read_all();
  Status write_pending_poses();
  Status write_tasks_and_failures();
  Status write_fluents_and_occasions();
  Status write_designators();
  Status write_episode_row();
  void problem(const std::string& kind, const std::string& example);
  void seen(TimeNs t) { last_time_ = std::max(last_time_, t); }
  Result<std::int64_t> symbol_atom(log::SymbolId id) { return terms_.symbol_atom(id, reader_->symbol(id)); }
  Result<std::int64_t> status_atom(log::TaskStatus status);
  void report_progress(bool final);

  Database& db_;
  const std::string& path_;
  const ImportOptions& options_;
  source::EpisodeSource& source_;
  std::size_t index_;
  std::unique_ptr<log::Reader> reader_;
  CollectingReporter reporter_;
  std::chrono::steady_clock::time_point started_;
  std::uint64_t file_bytes_ = 0;

  std::int64_t episode_ = 0;
  std::int64_t next_task_ = 1;
  std::int64_t next_failure_ = 1;
  std::uint64_t events_ = 0;
  TimeNs last_time_ = 0;

  TermInterner terms_;
  PoseBlockWriter poses_;
  Statement insert_event_;
  Statement insert_annotation_;

  std::vector<std::int64_t> frame_terms_;  // by SymbolId; 0: not interned yet
  std::vector<TaskRecord> tasks_;
  std::unordered_map<std::uint64_t, std::size_t> task_index_;  // log id -> tasks_ index
  std::vector<std::pair<std::uint64_t, log::TaskStatusChange>> status_changes_;
  std::vector<log::TaskEnd> task_ends_;
  std::vector<FailureRecord> failures_;
  std::map<std::int64_t, std::vector<Change>> fluents_;  // fluent atom -> changes
  std::map<std::int64_t, std::vector<Edge>> occasions_;  // occasion term -> edges
  std::vector<DesignatorRecord> designators_;
  std::vector<DesignatorEvent> properties_;
  std::vector<DesignatorEvent> equates_;
  std::vector<DesignatorEvent> resolutions_;
  std::int64_t status_atoms_[7] = {0, 0, 0, 0, 0, 0, 0};

  std::map<std::string, Problem> problems_;
};

void EpisodeImport::problem(const std::string& kind, const std::string& example) {
  Problem& p = problems_[kind];
  if (p.count++ == 0) p.example = example;
}

Result<std::int64_t> EpisodeImport::status_atom(log::TaskStatus status) {
  const auto index = static_cast<std::size_t>(status);
  if (index == 0 || index > 6) return Status::corruption("unknown task status " + std::to_string(index));
  if (status_atoms_[index] == 0) {
    Result<std::int64_t> id = terms_.atom(log::task_status_name(status));
    if (!id) return id;
    status_atoms_[index] = *id;
  }
  return status_atoms_[index];
}

Result<std::int64_t> EpisodeImport::next_id(const char* sql) {
  Statement stmt;
  CRAMQ_RETURN_IF_ERROR(stmt.prepare(db_.handle(), sql));
  Result<bool> row = stmt.step();
  if (!row) return row.status();
  std::int64_t value = *row ? stmt.column_int(0) : 0;
  stmt.reset();
  return value + 1;
}

Status EpisodeImport::delete_episode(std::int64_t episode) {
  static const char* const kDeletes[] = {
      "DELETE FROM task_closure WHERE descendant IN (SELECT task FROM tasks WHERE episode = ?1)",
      "DELETE FROM task_status WHERE task IN (SELECT task FROM tasks WHERE episode = ?1)",
      "DELETE FROM failure_attributes WHERE failure IN (SELECT failure FROM failures WHERE episode = ?1)",
      "DELETE FROM failures WHERE episode = ?1",
      "DELETE FROM tasks WHERE episode = ?1",
      "DELETE FROM fluents WHERE episode = ?1",
      "DELETE FROM designator_properties WHERE designator IN "
      "(SELECT designator FROM designators WHERE episode = ?1)",
      "DELETE FROM designator_equates WHERE designator IN (SELECT designator FROM designators WHERE episode "
      "= ?1)",
      "DELETE FROM designator_newest WHERE designator IN (SELECT designator FROM designators WHERE episode = "
      "?1)",
      "DELETE FROM designator_chain WHERE designator IN (SELECT designator FROM designators WHERE episode = "
      "?1)",
      "DELETE FROM designator_values WHERE episode = ?1",
      "DELETE FROM designators WHERE episode = ?1",
      "DELETE FROM occasions WHERE episode = ?1",
      "DELETE FROM events WHERE episode = ?1",
      "DELETE FROM pose_blocks WHERE episode = ?1",
      "DELETE FROM annotations WHERE episode = ?1",
      "DELETE FROM episodes WHERE episode = ?1",
  };
  for (const char* sql : kDeletes) {
    Statement stmt;
    CRAMQ_RETURN_IF_ERROR(stmt.prepare(db_.handle(), sql));
    stmt.bind(1, episode);
    CRAMQ_RETURN_IF_ERROR(stmt.run());
  }
  return Status::ok();
}

Status EpisodeImport::prepare_statements() {
  CRAMQ_RETURN_IF_ERROR(terms_.prepare(db_.handle()));
  CRAMQ_RETURN_IF_ERROR(poses_.prepare(db_.handle(), episode_));
  CRAMQ_RETURN_IF_ERROR(
      insert_event_.prepare(db_.handle(), "INSERT INTO events (episode, term, t) VALUES (?1, ?2, ?3)"));
  CRAMQ_RETURN_IF_ERROR(insert_annotation_.prepare(
      db_.handle(), "INSERT INTO annotations (episode, key, text, t) VALUES (?1, ?2, ?3, ?4)"));
  insert_event_.bind(1, episode_);
  insert_annotation_.bind(1, episode_);
  return Status::ok();
}

Result<ImportOutcome> EpisodeImport::run() {
  started_ = std::chrono::steady_clock::now();
  if (db_.read_only()) return Status::invalid_argument(db_.path() + ": opened read-only; cannot import");
  std::error_code ec;
  if (std::filesystem::is_directory(path_, ec)) return Status::invalid_argument(path_ + ": is a directory");
  file_bytes_ = std::filesystem::file_size(path_, ec);
  Result<std::unique_ptr<log::Reader>> reader = source_.open(index_, &reporter_);
  if (!reader) return in_file(reader.status(), path_);
  reader_ = std::move(reader).value();

  ImportOutcome outcome;
  outcome.uuid = log::uuid_to_string(reader_->header().uuid);

  // BEGIN IMMEDIATE takes the write lock now: ids read below stay ours until COMMIT, and a second
  // importer waits here (busy timeout) instead of failing at its first write.
  CRAMQ_RETURN_IF_ERROR(in_file(db_.exec("BEGIN IMMEDIATE"), path_));
  auto fail = [&](const Status& status) {
    sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
    return in_file(status, path_);
  };

  Statement existing;
  Status status =
      existing.prepare(db_.handle(), "SELECT episode, integrity, events FROM episodes WHERE uuid = ?1");
  if (!status) return fail(status);
  existing.bind(1, std::string_view(outcome.uuid));
  Result<bool> found = existing.step();
  if (!found) return fail(found.status());
  if (*found) {
    outcome.episode = existing.column_int(0);
    const std::string integrity = existing.column_text(1);
    outcome.integrity = integrity == "truncated" ? log::Integrity::kTruncated
                        : integrity == "damaged" ? log::Integrity::kDamaged
                                                 : log::Integrity::kComplete;
    outcome.events = static_cast<std::uint64_t>(existing.column_int(2));
    existing.reset();
    if (!options_.replace) {
      sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
      outcome.already_present = true;
      return outcome;
    }
    // Keep the episode's id, so that its designator terms (keyed by episode) are reused.
    episode_ = outcome.episode;
    outcome.replaced = true;
    status = delete_episode(episode_);
    if (!status) return fail(status);
  } else {
    existing.reset();
    Result<std::int64_t> id = next_id("SELECT max(episode) FROM episodes");
    if (!id) return fail(id.status());
    episode_ = *id;
  }
  Result<std::int64_t> next_term = next_id("SELECT max(term) FROM terms");
  Result<std::int64_t> next_task = next_id("SELECT max(task) FROM tasks");
  Result<std::int64_t> next_failure = next_id("SELECT max(failure) FROM failures");
  for (const auto* r : {&next_term, &next_task, &next_failure}) {
    if (!*r) return fail(r->status());
  }
  next_task_ = *next_task;
  next_failure_ = *next_failure;
  terms_.begin_log(episode_, *next_term);

  status = prepare_statements();
  if (status) status = read_all();
  if (status) status = write_pending_poses();
  if (status) status = write_tasks_and_failures();
  if (status) status = write_fluents_and_occasions();
  if (status) status = write_designators();
  if (status) status = write_episode_row();
  if (status) status = db_.exec("COMMIT");
  if (!status) return fail(status);

  const log::ReadStats& stats = reader_->stats();
  outcome.episode = episode_;
  outcome.integrity = stats.integrity;
  outcome.events = events_;
  if (stats.integrity != log::Integrity::kComplete) {
    std::string line = std::string(log::integrity_name(stats.integrity)) + ": ";
    if (stats.integrity == log::Integrity::kDamaged) {
      line += std::to_string(stats.bytes_dropped) + " unreadable bytes skipped";
      if (stats.chunks_dropped > 0) line += " (" + std::to_string(stats.chunks_dropped) + " chunks)";
      if (stats.events_dropped > 0) {
        line += ", " + std::to_string(stats.events_dropped) + " events lost with definitions they use";
      }
      line += "; ";
    }
    line += "imported the " + std::to_string(events_) + " events salvaged; episode marked " +
            log::integrity_name(stats.integrity);
    outcome.warnings.push_back(line);
    for (const std::string& report : reporter_.lines()) outcome.warnings.push_back("  " + report);
    if (reporter_.dropped_lines() > 0) {
      outcome.warnings.push_back("  ... and " + std::to_string(reporter_.dropped_lines()) +
                                 " more report(s)");
    }
  }
  for (const auto& [kind, p] : problems_) {
    outcome.warnings.push_back(std::to_string(p.count) + " " + kind + " (first: " + p.example + ")");
  }
  for (std::string& note : source_.notes(index_)) outcome.warnings.push_back(std::move(note));
  report_progress(true);
  return outcome;
}

void EpisodeImport::report_progress(bool final) {
  if (!options_.progress) return;
  ImportProgress progress;
  progress.log_path = path_;
  progress.events = events_;
  progress.file_bytes = file_bytes_;
  // The reader does not expose its file position; decoded bytes, with the compression ratio of logs
  // already imported, let the caller estimate it.
  progress.bytes_decoded = reader_->stats().bytes_uncompressed;
  progress.finished = final;
  progress.elapsed_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  options_.progress(progress);
}

Status EpisodeImport::read_all() {
  log::Record record;
  for (;;) {
    Result<bool> more = reader_->next(record);
    if (!more) return more.status();
    if (!*more) break;
    const bool is_event =
        !std::holds_alternative<log::SymbolDef>(record) && !std::holds_alternative<log::TermDef>(record);
    CRAMQ_RETURN_IF_ERROR(std::visit([this](const auto& r) { return handle(r); }, record));
    if (is_event && ++events_ % kProgressEvery == 0) report_progress(false);
  }
  return Status::ok();
}

Status EpisodeImport::handle(const log::TermDef& def) {
  std::string_view symbol;
  if (def.kind == TermKind::kAtom || def.kind == TermKind::kCompound) symbol = reader_->symbol(def.symbol);
  return terms_.define(def, symbol);
}

Status EpisodeImport::handle(const log::TaskBegin& r) {
  seen(r.t);
  if (task_index_.count(r.task) != 0) {
    problem("duplicate task begins ignored", "task " + std::to_string(r.task));
    return Status::ok();
  }
  Result<std::int64_t> name = symbol_atom(r.name);
  if (!name) return name.status();
  TaskRecord task;
  task.log_id = r.task;
  task.parent_log_id = r.parent;
  task.name = *name;
  task.name_text = std::string(reader_->symbol(r.name));
  if (r.goal != log::kNoTerm) task.goal = terms_.term(r.goal);
  task.t_start = r.t;
  Result<std::int64_t> created = status_atom(log::TaskStatus::kCreated);
  if (!created) return created.status();
  task.statuses.push_back(Change{r.t, *created});
  task_index_[r.task] = tasks_.size();
  tasks_.push_back(std::move(task));
  return Status::ok();
}

Status EpisodeImport::handle(const log::TaskStatusChange& r) {
  seen(r.t);
  status_changes_.emplace_back(r.task, r);
  return Status::ok();
}

Status EpisodeImport::handle(const log::TaskEnd& r) {
  seen(r.t);
  task_ends_.push_back(r);
  return Status::ok();
}

Status EpisodeImport::handle(const log::Failure& r) {
  seen(r.t);
  FailureRecord failure;
  failure.log_id = r.failure;
  failure.task_log_id = r.task;
  Result<std::int64_t> cls = symbol_atom(r.class_name);
  if (!cls) return cls.status();
  failure.class_term = *cls;
  for (const log::FailureAttribute& attribute : r.attributes) {
    Result<std::int64_t> name = symbol_atom(attribute.name);
    if (!name) return name.status();
    failure.attributes.emplace_back(*name, terms_.term(attribute.value));
  }
  failure.t = r.t;
  failures_.push_back(std::move(failure));
  return Status::ok();
}

Status EpisodeImport::handle(const log::FluentChange& r) {
  seen(r.t);
  Result<std::int64_t> fluent = symbol_atom(r.fluent);
  if (!fluent) return fluent.status();
  fluents_[*fluent].push_back(Change{r.t, terms_.term(r.value)});
  return Status::ok();
}

Status EpisodeImport::handle(const log::DesignatorCreate& r) {
  seen(r.t);
  DesignatorRecord designator;
  designator.log_id = r.designator;
  switch (r.type) {
    case log::DesignatorType::kObject:
      designator.type = "object";
      break;
    case log::DesignatorType::kLocation:
      designator.type = "location";
      break;
    case log::DesignatorType::kAction:
      designator.type = "action";
      break;
    default:
      problem("designators of unknown type skipped", "designator " + std::to_string(r.designator));
      return Status::ok();
  }
  designator.t_created = r.t;
  for (log::TermId property : r.properties) designator.properties.push_back(terms_.term(property));
  designators_.push_back(std::move(designator));
  return Status::ok();
}

Status EpisodeImport::handle(const log::DesignatorProperty& r) {
  seen(r.t);
  properties_.push_back(DesignatorEvent{r.designator, 0, terms_.term(r.property), r.asserted, r.t});
  return Status::ok();
}

Status EpisodeImport::handle(const log::DesignatorEquate& r) {
  seen(r.t);
  equates_.push_back(DesignatorEvent{r.designator, r.previous, 0, true, r.t});
  return Status::ok();
}

Status EpisodeImport::handle(const log::DesignatorResolve& r) {
  seen(r.t);
  resolutions_.push_back(DesignatorEvent{r.designator, 0, terms_.term(r.value), true, r.t});
  return Status::ok();
}

Status EpisodeImport::handle(const log::OccasionBegin& r) {
  seen(r.t);
  occasions_[terms_.term(r.occasion)].push_back(Edge{r.t, true});
  return Status::ok();
}

Status EpisodeImport::handle(const log::OccasionEnd& r) {
  seen(r.t);
  occasions_[terms_.term(r.occasion)].push_back(Edge{r.t, false});
  return Status::ok();
}

Status EpisodeImport::handle(const log::EventOccurred& r) {
  seen(r.t);
  insert_event_.bind(2, terms_.term(r.event));
  insert_event_.bind(3, r.t);
  return insert_event_.run();
}

Status EpisodeImport::handle(const log::Annotation& r) {
  seen(r.t);
  insert_annotation_.bind_static_text(2, reader_->symbol(r.key));
  insert_annotation_.bind_static_text(3, r.text);
  insert_annotation_.bind(4, r.t);
  return insert_annotation_.run();
}

Status EpisodeImport::handle(const log::PoseSample& r) {
  seen(r.t);
  if (r.frame >= frame_terms_.size()) {
    if (r.frame > frame_terms_.size() + (1u << 20)) return Status::corruption("implausible frame symbol id");
    frame_terms_.resize(static_cast<std::size_t>(r.frame) + 1);
  }
  std::int64_t& frame_term = frame_terms_[r.frame];
  if (frame_term == 0) {
    Result<std::int64_t> atom = symbol_atom(r.frame);
    if (!atom) return atom.status();
    frame_term = *atom;
  }
  PoseBlockSample sample;
  sample.t = r.t;
  sample.value = {r.pose.position.x(),    r.pose.position.y(),    r.pose.position.z(),
                  r.pose.orientation.w(), r.pose.orientation.x(), r.pose.orientation.y(),
                  r.pose.orientation.z()};
  return poses_.add(r.frame, frame_term, sample);
}

Status EpisodeImport::write_pending_poses() {
  std::vector<std::size_t> unsorted;
  CRAMQ_RETURN_IF_ERROR(poses_.finish(unsorted));
  for (std::size_t slot : unsorted) {
    problem("pose frames out of time order in the log (intervals recomputed)",
            "frame " + std::string(reader_->symbol(static_cast<log::SymbolId>(slot))));
  }
  return Status::ok();
}

Status EpisodeImport::write_tasks_and_failures() {
  // Status changes and ends can come before their task's begin in file order (other threads), so they
  // are attached only now.
  for (const auto& [log_id, change] : status_changes_) {
    auto it = task_index_.find(log_id);
    if (it == task_index_.end()) {
      problem("status changes of tasks that never began ignored", "task " + std::to_string(log_id));
      continue;
    }
    Result<std::int64_t> atom = status_atom(change.status);
    if (!atom) return atom.status();
    tasks_[it->second].statuses.push_back(Change{change.t, *atom});
  }
  for (const log::TaskEnd& end : task_ends_) {
    auto it = task_index_.find(end.task);
    if (it == task_index_.end()) {
      problem("ends of tasks that never began ignored", "task " + std::to_string(end.task));
      continue;
    }
    TaskRecord& task = tasks_[it->second];
    if (task.ended) {
      problem("repeated task ends ignored", "task " + std::to_string(end.task));
      continue;
    }
    Result<std::int64_t> atom = status_atom(end.outcome);
    if (!atom) return atom.status();
    task.ended = true;
    task.t_end = end.t;
    if (end.t < task.t_start) {
      // A clock that went backwards, or a forged log: stored as it reads, the task's status intervals
      // would be inverted (Created holding after the end, #14 item 7). The task ends when it began.
      problem("task ends before their begin clamped to the begin",
              "task " + std::to_string(end.task) + " ends at " + std::to_string(end.t) + " ns, began at " +
                  std::to_string(task.t_start) + " ns");
      task.t_end = task.t_start;
    }
    task.outcome = *atom;
    if (end.result != log::kNoTerm) task.result = terms_.term(end.result);
    // Status changes outside [begin, end] would leave a status holding before the task or after it.
    bool outside = false;
    for (Change& change : task.statuses) {
      TimeNs clamped = std::clamp(change.t, task.t_start, task.t_end);
      if (clamped != change.t) outside = true;
      change.t = clamped;
    }
    if (outside)
      problem("task status changes outside their task clamped into it", "task " + std::to_string(end.task));
    task.statuses.push_back(Change{task.t_end, *atom});
  }

  std::vector<std::int64_t> parents(tasks_.size(), -1);
  for (std::size_t i = 0; i < tasks_.size(); ++i) {
    if (tasks_[i].parent_log_id == log::kNoTask) continue;
    auto it = task_index_.find(tasks_[i].parent_log_id);
    if (it == task_index_.end()) {
      problem("tasks whose parent never began stored as top-level",
              "task " + std::to_string(tasks_[i].log_id));
      continue;
    }
    parents[i] = static_cast<std::int64_t>(it->second);
  }
  std::uint64_t cycles = 0;
  std::vector<ClosureRow> closure = task_closure(parents, &cycles);
  if (cycles > 0) problem("task parent cycles cut", std::to_string(cycles) + " cycle(s)");
  std::vector<std::string> paths;
  {
    std::vector<std::string> names;
    std::vector<TimeNs> starts;
    names.reserve(tasks_.size());
    starts.reserve(tasks_.size());
    for (const TaskRecord& task : tasks_) {
      names.push_back(task.name_text);
      starts.push_back(task.t_start);
    }
    paths = task_paths(parents, names, starts);
  }

  Statement insert_task;
  CRAMQ_RETURN_IF_ERROR(insert_task.prepare(
      db_.handle(),
      "INSERT INTO tasks (task, episode, log_id, parent, name, goal, t_start, t_end, outcome, result, path) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)"));
  Statement insert_status;
  CRAMQ_RETURN_IF_ERROR(insert_status.prepare(
      db_.handle(), "INSERT INTO task_status (task, status, t_begin, t_end) VALUES (?1, ?2, ?3, ?4)"));
  const std::int64_t first_task = next_task_;
  insert_task.bind(2, episode_);
  for (std::size_t i = 0; i < tasks_.size(); ++i) {
    const TaskRecord& task = tasks_[i];
    const std::int64_t id = first_task + static_cast<std::int64_t>(i);
    insert_task.bind(1, id);
    insert_task.bind(3, static_cast<std::int64_t>(task.log_id));
    insert_task.bind(4,
                     parents[i] >= 0 ? std::optional<std::int64_t>(first_task + parents[i]) : std::nullopt);
    insert_task.bind(5, task.name);
    insert_task.bind(6, task.goal);
    insert_task.bind(7, task.t_start);
    insert_task.bind(8, task.ended ? std::optional<std::int64_t>(task.t_end) : std::nullopt);
    insert_task.bind(9, task.ended ? std::optional<std::int64_t>(task.outcome) : std::nullopt);
    insert_task.bind(10, task.result);
    insert_task.bind(11, std::string_view(paths[i]));
    CRAMQ_RETURN_IF_ERROR(insert_task.run());
    for (const Interval& interval : value_intervals(task.statuses)) {
      insert_status.bind(1, id);
      insert_status.bind(2, interval.value);
      insert_status.bind(3, interval.begin);
      insert_status.bind(4, interval.end);
      CRAMQ_RETURN_IF_ERROR(insert_status.run());
    }
  }
  next_task_ += static_cast<std::int64_t>(tasks_.size());

  Statement insert_closure;
  CRAMQ_RETURN_IF_ERROR(insert_closure.prepare(
      db_.handle(), "INSERT INTO task_closure (ancestor, descendant, depth) VALUES (?1, ?2, ?3)"));
  for (const ClosureRow& row : closure) {
    insert_closure.bind(1, first_task + static_cast<std::int64_t>(row.ancestor));
    insert_closure.bind(2, first_task + static_cast<std::int64_t>(row.descendant));
    insert_closure.bind(3, row.depth);
    CRAMQ_RETURN_IF_ERROR(insert_closure.run());
  }

  Statement insert_failure;
  CRAMQ_RETURN_IF_ERROR(insert_failure.prepare(
      db_.handle(),
      "INSERT INTO failures (failure, episode, log_id, task, class, t) VALUES (?1, ?2, ?3, ?4, ?5, ?6)"));
  Statement insert_attribute;
  CRAMQ_RETURN_IF_ERROR(insert_attribute.prepare(
      db_.handle(), "INSERT OR REPLACE INTO failure_attributes (failure, name, value) VALUES (?1, ?2, ?3)"));
  std::unordered_map<std::uint64_t, bool> failure_seen;
  insert_failure.bind(2, episode_);
  for (const FailureRecord& failure : failures_) {
    auto task = task_index_.find(failure.task_log_id);
    if (task == task_index_.end()) {
      problem("failures of tasks that never began ignored", "failure " + std::to_string(failure.log_id));
      continue;
    }
    if (failure_seen[failure.log_id]) {
      problem("repeated failure ids ignored", "failure " + std::to_string(failure.log_id));
      continue;
    }
    failure_seen[failure.log_id] = true;
    const std::int64_t id = next_failure_++;
    insert_failure.bind(1, id);
    insert_failure.bind(3, static_cast<std::int64_t>(failure.log_id));
    insert_failure.bind(4, first_task + static_cast<std::int64_t>(task->second));
    insert_failure.bind(5, failure.class_term);
    insert_failure.bind(6, failure.t);
    CRAMQ_RETURN_IF_ERROR(insert_failure.run());
    // A repeated attribute name: the last one wins (failure_attributes is keyed by name).
    for (const auto& [name, value] : failure.attributes) {
      insert_attribute.bind(1, id);
      insert_attribute.bind(2, name);
      insert_attribute.bind(3, value);
      CRAMQ_RETURN_IF_ERROR(insert_attribute.run());
    }
  }
  return Status::ok();
}

Status EpisodeImport::write_fluents_and_occasions() {
  Statement insert_fluent;
  CRAMQ_RETURN_IF_ERROR(insert_fluent.prepare(
      db_.handle(),
      "INSERT INTO fluents (episode, fluent, value, t_begin, t_end) VALUES (?1, ?2, ?3, ?4, ?5)"));
  insert_fluent.bind(1, episode_);
  for (auto& [fluent, changes] : fluents_) {
    for (const Interval& interval : value_intervals(std::move(changes))) {
      insert_fluent.bind(2, fluent);
      insert_fluent.bind(3, interval.value);
      insert_fluent.bind(4, interval.begin);
      insert_fluent.bind(5, interval.end);
      CRAMQ_RETURN_IF_ERROR(insert_fluent.run());
    }
  }
  Statement insert_occasion;
  CRAMQ_RETURN_IF_ERROR(insert_occasion.prepare(
      db_.handle(), "INSERT INTO occasions (episode, term, t_begin, t_end) VALUES (?1, ?2, ?3, ?4)"));
  insert_occasion.bind(1, episode_);
  Statement find_text;
  CRAMQ_RETURN_IF_ERROR(find_text.prepare(db_.handle(), "SELECT text FROM terms WHERE term = ?1"));
  auto text_of = [&](std::int64_t term) {
    find_text.bind(1, term);
    Result<bool> row = find_text.step();
    std::string text = row.is_ok() && *row ? find_text.column_text(0) : std::to_string(term);
    find_text.reset();
    return text;
  };
  for (auto& [occasion, edges] : occasions_) {
    EdgeIntervals result = edge_intervals(std::move(edges));
    if (result.ends_without_begin > 0) {
      problem("occasion ends without a begin ignored", text_of(occasion));
    }
    if (result.repeated_begins > 0) problem("repeated occasion begins ignored", text_of(occasion));
    for (const Interval& interval : result.intervals) {
      insert_occasion.bind(2, occasion);
      insert_occasion.bind(3, interval.begin);
      insert_occasion.bind(4, interval.end);
      CRAMQ_RETURN_IF_ERROR(insert_occasion.run());
    }
  }
  return Status::ok();
}

Status EpisodeImport::write_designators() {
  std::unordered_map<std::uint64_t, std::size_t> index;  // log id -> designators_ index
  std::vector<std::int64_t> ids;
  std::vector<DesignatorRecord> kept;
  for (DesignatorRecord& designator : designators_) {
    if (index.count(designator.log_id) != 0) {
      problem("repeated designator creations ignored", "designator " + std::to_string(designator.log_id));
      continue;
    }
    Result<std::int64_t> id = terms_.designator(designator.log_id);
    if (!id) return id.status();
    index[designator.log_id] = kept.size();
    ids.push_back(*id);
    kept.push_back(std::move(designator));
  }
  auto lookup = [&](std::uint64_t log_id, const char* what) -> std::optional<std::size_t> {
    auto it = index.find(log_id);
    if (it != index.end()) return it->second;
    problem(std::string(what) + " of designators never created ignored",
            "designator " + std::to_string(log_id));
    return std::nullopt;
  };

  Statement insert;
  CRAMQ_RETURN_IF_ERROR(insert.prepare(
      db_.handle(),
      "INSERT INTO designators (designator, episode, log_id, type, t_created) VALUES (?1, ?2, ?3, ?4, ?5)"));
  insert.bind(2, episode_);
  std::map<std::pair<std::size_t, std::int64_t>, std::vector<Edge>> properties;
  std::vector<TimeNs> created;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    insert.bind(1, ids[i]);
    insert.bind(3, static_cast<std::int64_t>(kept[i].log_id));
    insert.bind_static_text(4, kept[i].type);
    insert.bind(5, kept[i].t_created);
    CRAMQ_RETURN_IF_ERROR(insert.run());
    created.push_back(kept[i].t_created);
    for (std::int64_t property : kept[i].properties) {
      properties[{i, property}].push_back(Edge{kept[i].t_created, true});
    }
  }
  for (const DesignatorEvent& event : properties_) {
    if (auto i = lookup(event.designator, "property changes")) {
      properties[{*i, event.term}].push_back(Edge{event.t, event.asserted});
    }
  }
  Statement insert_property;
  CRAMQ_RETURN_IF_ERROR(insert_property.prepare(
      db_.handle(),
      "INSERT INTO designator_properties (designator, property, t_begin, t_end) VALUES (?1, ?2, ?3, ?4)"));
  for (auto& [key, edges] : properties) {
    EdgeIntervals result = edge_intervals(std::move(edges));
    if (result.ends_without_begin > 0) {
      problem("retractions of properties a designator did not have ignored",
              "designator term " + std::to_string(ids[key.first]));
    }
    for (const Interval& interval : result.intervals) {
      insert_property.bind(1, ids[key.first]);
      insert_property.bind(2, key.second);
      insert_property.bind(3, interval.begin);
      insert_property.bind(4, interval.end);
      CRAMQ_RETURN_IF_ERROR(insert_property.run());
    }
  }

  std::vector<std::vector<Change>> values(kept.size());
  for (const DesignatorEvent& event : resolutions_) {
    if (auto i = lookup(event.designator, "resolutions")) values[*i].push_back(Change{event.t, event.term});
  }
  Statement insert_value;
  CRAMQ_RETURN_IF_ERROR(insert_value.prepare(db_.handle(),
                                             "INSERT INTO designator_values (designator, value, t_begin, "
                                             "t_end, episode) VALUES (?1, ?2, ?3, ?4, ?5)"));
  insert_value.bind(5, episode_);
  for (std::size_t i = 0; i < kept.size(); ++i) {
    for (const Interval& interval : value_intervals(std::move(values[i]))) {
      insert_value.bind(1, ids[i]);
      insert_value.bind(2, interval.value);
      insert_value.bind(3, interval.begin);
      insert_value.bind(4, interval.end);
      CRAMQ_RETURN_IF_ERROR(insert_value.run());
    }
  }

  std::vector<Equate> equates;
  Statement insert_equate;
  CRAMQ_RETURN_IF_ERROR(
      insert_equate.prepare(db_.handle(),
                            // The same pair equated twice: the first time is when they became equal.
                            "INSERT INTO designator_equates (designator, previous, t) VALUES (?1, ?2, ?3) "
                            "ON CONFLICT (designator, previous) DO UPDATE SET t = min(t, excluded.t)"));
  for (const DesignatorEvent& event : equates_) {
    auto newer = lookup(event.designator, "equates");
    auto previous = lookup(event.other, "equates");
    if (!newer || !previous) continue;
    equates.push_back(Equate{*newer, *previous, event.t});
    insert_equate.bind(1, ids[*newer]);
    insert_equate.bind(2, ids[*previous]);
    insert_equate.bind(3, event.t);
    CRAMQ_RETURN_IF_ERROR(insert_equate.run());
  }
  Chains chains = designator_chains(created, std::move(equates));
  Statement insert_chain;
  CRAMQ_RETURN_IF_ERROR(insert_chain.prepare(
      db_.handle(), "INSERT INTO designator_chain (designator, member, t_from) VALUES (?1, ?2, ?3)"));
  for (const ChainPair& pair : chains.pairs) {
    insert_chain.bind(1, ids[pair.designator]);
    insert_chain.bind(2, ids[pair.member]);
    insert_chain.bind(3, pair.t_from);
    CRAMQ_RETURN_IF_ERROR(insert_chain.run());
  }
  Statement insert_newest;
  CRAMQ_RETURN_IF_ERROR(insert_newest.prepare(
      db_.handle(),
      "INSERT INTO designator_newest (designator, newest, t_begin, t_end) VALUES (?1, ?2, ?3, ?4)"));
  for (const NewestRow& row : chains.newest) {
    insert_newest.bind(1, ids[row.designator]);
    insert_newest.bind(2, ids[row.newest]);
    insert_newest.bind(3, row.begin);
    insert_newest.bind(4, row.end);
    CRAMQ_RETURN_IF_ERROR(insert_newest.run());
  }
  return Status::ok();
}

Status EpisodeImport::write_episode_row() {
  const log::EpisodeHeader& header = reader_->header();
  const log::ReadStats& stats = reader_->stats();
  std::string name = std::filesystem::path(path_).stem().string();
  std::optional<std::string> scenario;
  std::string metadata = header.metadata_json.empty() ? "{}" : header.metadata_json;
  nlohmann::json json = nlohmann::json::parse(metadata, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded() || !json.is_object()) {
    problem("episode metadata is not a JSON object; stored as {}", metadata.substr(0, 40));
    metadata = "{}";
  } else {
    if (json.contains("name") && json["name"].is_string()) name = json["name"].get<std::string>();
    if (json.contains("scenario") && json["scenario"].is_string())
      scenario = json["scenario"].get<std::string>();
  }
  std::error_code ec;
  std::string source = std::filesystem::absolute(path_, ec).lexically_normal().string();
  if (ec) source = path_;

  Statement insert;
  CRAMQ_RETURN_IF_ERROR(insert.prepare(
      db_.handle(),
      "INSERT INTO episodes (episode, uuid, name, scenario, wall_start_ns, duration_ns, metadata, "
      "source_file, "
      "integrity, chunks_read, chunks_dropped, bytes_dropped, events, events_dropped, imported_at, damage) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16)"));
  const std::string uuid = log::uuid_to_string(header.uuid);
  const std::string imported_at = now_iso8601();
  insert.bind(1, episode_);
  insert.bind(2, std::string_view(uuid));
  insert.bind(3, std::string_view(name));
  if (scenario) {
    insert.bind(4, std::string_view(*scenario));
  } else {
    insert.bind_null(4);
  }
  insert.bind(5, header.wall_clock_start_ns);
  insert.bind(6, last_time_);
  insert.bind(7, std::string_view(metadata));
  insert.bind(8, std::string_view(source));
  insert.bind_static_text(9, log::integrity_name(stats.integrity));
  insert.bind(10, static_cast<std::int64_t>(stats.chunks_read));
  insert.bind(11, static_cast<std::int64_t>(stats.chunks_dropped));
  insert.bind(12, static_cast<std::int64_t>(stats.bytes_dropped));
  insert.bind(13, static_cast<std::int64_t>(events_));
  insert.bind(14, static_cast<std::int64_t>(stats.events_dropped));
  insert.bind(15, std::string_view(imported_at));
  if (stats.integrity != log::Integrity::kComplete && !reporter_.lines().empty()) {
    insert.bind(16, std::string_view(reporter_.lines().front()));
  } else {
    insert.bind_null(16);
  }
  return insert.run();
}

// The source's options with the importer's: a cramq log is decoded on a second thread if asked.
source::SourceOptions source_options(const ImportOptions& opts) {
  source::SourceOptions options = opts.source;
  options.decode_thread = opts.decode_thread;
  return options;
}

}  // namespace

Result<ImportOutcome> import_log(Database& db, const std::string& log_path, const ImportOptions& opts) {
  if (db.backend() == Backend::kPostgres) {
    Result<std::vector<ImportOutcome>> outcomes = postgres::import_file(db, log_path, opts);
    if (!outcomes) return outcomes.status();
    if (outcomes->size() != 1) {
      return Status::invalid_argument(log_path + ": holds " + std::to_string(outcomes->size()) +
                                      " episodes; import it with import_file");
    }
    return std::move(outcomes->front());
  }
  Result<std::unique_ptr<source::EpisodeSource>> source = source::open_source(log_path, source_options(opts));
  if (!source) return in_file(source.status(), log_path);
  if ((*source)->episodes() != 1) {
    return Status::invalid_argument(log_path + ": holds " + std::to_string((*source)->episodes()) +
                                    " episodes; import it with import_file");
  }
  EpisodeImport import(db, log_path, opts, **source, 0);
  return import.run();
}

Result<std::vector<ImportOutcome>> import_file(Database& db, const std::string& path,
                                               const ImportOptions& opts) {
  if (db.backend() == Backend::kPostgres) return postgres::import_file(db, path, opts);
  Result<std::unique_ptr<source::EpisodeSource>> source = source::open_source(path, source_options(opts));
  if (!source) return in_file(source.status(), path);
  std::vector<ImportOutcome> outcomes;
  for (std::size_t i = 0; i < (*source)->episodes(); ++i) {
    EpisodeImport import(db, path, opts, **source, i);
    Result<ImportOutcome> outcome = import.run();
    if (!outcome) return outcome.status();
    outcomes.push_back(std::move(outcome).value());
  }
  return outcomes;
}

Result<std::vector<std::string>> list_logs(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Status::not_found(path + ": no such file or directory");
  if (!std::filesystem::is_directory(path, ec)) return std::vector<std::string>{path};
  std::vector<std::string> logs;
  for (const auto& entry : std::filesystem::directory_iterator(path, ec)) {
    if (entry.is_regular_file(ec) && source::is_episode_file(entry.path().string()))
      logs.push_back(entry.path().string());
  }
  if (ec) return Status::io_error(path + ": cannot list directory: " + ec.message());
  std::sort(logs.begin(), logs.end());
  return logs;
}

Result<std::unique_ptr<Database>> import_to_temporary(const std::vector<std::string>& logs,
                                                      std::vector<ImportOutcome>* outcomes,
                                                      const ImportOptions& opts) {
  Result<std::unique_ptr<Database>> db = Database::create_temporary();
  if (!db) return db;
  // A scratch database needs no durability: a crash loses nothing that the logs do not still hold.
  CRAMQ_RETURN_IF_ERROR((*db)->exec("PRAGMA synchronous = OFF"));
  for (const std::string& path : logs) {
    Result<std::vector<ImportOutcome>> imported = import_file(**db, path, opts);
    if (!imported) return imported.status();
    if (outcomes != nullptr) {
      for (ImportOutcome& outcome : *imported) outcomes->push_back(std::move(outcome));
    }
  }
  CRAMQ_RETURN_IF_ERROR((*db)->update_planner_statistics());
  return db;
}

}  // namespace cramq::store
