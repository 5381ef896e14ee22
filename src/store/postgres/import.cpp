#include "import.h"

#include <algorithm>
#include <cstring>
#include <optional>
#include <unordered_map>

#include "connection.h"
#include "copy_writer.h"
#include "cramq/core/quote.h"
#include "cramq/core/term_key.h"
#include "cramq/store/statement.h"

namespace cramq::store::postgres {

namespace {

constexpr const char* kTermsLock = "SELECT pg_advisory_xact_lock(7301852)";

// How a staged column becomes a server column.
enum class Map : char {
  kEpisode = 'E',  // the staged episode id -> the server's
  kTerm = 'T',     // a staged term id -> the server's (designators are terms)
  kTask = 'K',     // a staged task id -> the server's
  kFailure = 'F',  // a staged failure id -> the server's
  kInt = 'I',
  kReal = 'R',
  kText = 'S',
};

// One per-episode table: the staged SELECT (?1 = the staged episode) and the server's columns, in the
// same order, with how each maps.
struct TableCopy {
  const char* table;
  const char* columns;
  const char* maps;
  const char* select;
};

const TableCopy kTables[] = {
    {"tasks", "task, episode, log_id, parent, name, goal, t_start, t_end, outcome, result, path",
     "KEIKTTIITTS",
     "SELECT task, episode, log_id, parent, name, goal, t_start, t_end, outcome, result, path FROM tasks "
     "WHERE episode = ?1"},
    {"task_closure", "episode, ancestor, descendant, depth", "EKKI",
     "SELECT t.episode, c.ancestor, c.descendant, c.depth FROM task_closure c JOIN tasks t ON t.task = "
     "c.ancestor WHERE t.episode = ?1"},
    {"task_status", "episode, task, status, t_begin, t_end", "EKTII",
     "SELECT t.episode, s.task, s.status, s.t_begin, s.t_end FROM task_status s JOIN tasks t ON t.task = "
     "s.task WHERE t.episode = ?1"},
    {"failures", "failure, episode, log_id, task, class, t", "FEIKTI",
     "SELECT failure, episode, log_id, task, class, t FROM failures WHERE episode = ?1"},
    {"failure_attributes", "episode, failure, name, value", "EFTT",
     "SELECT f.episode, a.failure, a.name, a.value FROM failure_attributes a JOIN failures f ON f.failure = "
     "a.failure WHERE f.episode = ?1"},
    {"fluents", "episode, fluent, value, t_begin, t_end", "ETTII",
     "SELECT episode, fluent, value, t_begin, t_end FROM fluents WHERE episode = ?1"},
    {"designators", "designator, episode, log_id, type, t_created", "TEISI",
     "SELECT designator, episode, log_id, type, t_created FROM designators WHERE episode = ?1"},
    {"designator_properties", "episode, designator, property, t_begin, t_end", "ETTII",
     "SELECT d.episode, p.designator, p.property, p.t_begin, p.t_end FROM designator_properties p JOIN "
     "designators d ON d.designator = p.designator WHERE d.episode = ?1"},
    {"designator_equates", "episode, designator, previous, t", "ETTI",
     "SELECT d.episode, q.designator, q.previous, q.t FROM designator_equates q JOIN designators d ON "
     "d.designator = q.designator WHERE d.episode = ?1"},
    {"designator_newest", "episode, designator, newest, t_begin, t_end", "ETTII",
     "SELECT d.episode, n.designator, n.newest, n.t_begin, n.t_end FROM designator_newest n JOIN "
     "designators d ON d.designator = n.designator WHERE d.episode = ?1"},
    {"designator_chain", "episode, designator, member, t_from", "ETTI",
     "SELECT d.episode, c.designator, c.member, c.t_from FROM designator_chain c JOIN designators d ON "
     "d.designator = c.designator WHERE d.episode = ?1"},
    {"designator_values", "designator, episode, value, t_begin, t_end", "TETII",
     "SELECT designator, episode, value, t_begin, t_end FROM designator_values WHERE episode = ?1"},
    {"occasions", "episode, term, t_begin, t_end", "ETII",
     "SELECT episode, term, t_begin, t_end FROM occasions WHERE episode = ?1"},
    {"events", "episode, term, t", "ETI", "SELECT episode, term, t FROM events WHERE episode = ?1"},
    // pose ids come from the column's default (poses_seq): nothing refers to them.
    {"poses", "episode, frame, t, t_end, x, y, z, qw, qx, qy, qz", "ETIIRRRRRRR",
     "SELECT episode, frame, t, t_end, x, y, z, qw, qx, qy, qz FROM poses WHERE episode = ?1 ORDER BY pose"},
    {"annotations", "episode, key, text, t", "ESSI",
     "SELECT episode, key, text, t FROM annotations WHERE episode = ?1"},
};

const char* const kEpisodeColumns =
    "episode, uuid, name, scenario, wall_start_ns, duration_ns, metadata, source_file, integrity, "
    "chunks_read, chunks_dropped, bytes_dropped, events, events_dropped, imported_at, damage";

struct StagedTerm {
  std::int64_t id = 0;
  int kind = 0;
  std::optional<std::string> functor;
  std::int64_t arity = 0;
  std::optional<std::int64_t> ival;
  std::optional<double> fval;
  std::string text;
  std::string key;
  std::vector<std::int64_t> args;
  std::optional<std::array<double, 7>> pose;
  int depth = -1;
};

std::uint64_t read_u64_le(const std::string& bytes, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i)
    v = (v << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]);
  return v;
}

// One file's episodes, staged in SQLite, copied to the server.
class Copier {
 public:
  Copier(Connection& pg, Database& stage, std::string path, bool replace)
      : pg_(pg), stage_(stage), path_(std::move(path)), replace_(replace) {}

  Result<std::vector<ImportOutcome>> run(std::vector<ImportOutcome> staged) {
    // Which episodes to copy, and their ids on the server.
    std::vector<bool> copy(staged.size(), false);
    for (std::size_t i = 0; i < staged.size(); ++i) {
      Result<Rows> found =
          pg_.query("SELECT episode, events FROM episodes WHERE uuid = $1", {staged[i].uuid});
      if (!found) return found.status();
      const std::int64_t staged_id = staged[i].episode;
      if (found->size() == 1 && !replace_) {
        episodes_[staged_id] = found->integer(0, 0);
        staged[i].already_present = true;
        staged[i].episode = found->integer(0, 0);
        staged[i].events = static_cast<std::uint64_t>(found->integer(0, 1));
        staged[i].warnings.clear();
        continue;
      }
      if (found->size() == 1) {
        episodes_[staged_id] = found->integer(0, 0);
        staged[i].replaced = true;
      } else {
        Result<Rows> id = pg_.query("SELECT nextval('episodes_seq')");
        if (!id) return id.status();
        episodes_[staged_id] = id->integer(0, 0);
      }
      copy[i] = true;
    }
    if (std::find(copy.begin(), copy.end(), true) == copy.end()) return staged;
    CRAMQ_RETURN_IF_ERROR(intern_terms());
    for (std::size_t i = 0; i < staged.size(); ++i) {
      if (!copy[i]) continue;
      const std::int64_t staged_id = staged[i].episode;
      Result<bool> copied = copy_episode(staged_id, staged[i].replaced);
      if (!copied) {
        pg_.rollback();
        return copied.status();
      }
      staged[i].episode = episodes_[staged_id];
      if (!*copied) {  // another importer committed the same UUID first
        Result<Rows> found =
            pg_.query("SELECT episode, events FROM episodes WHERE uuid = $1", {staged[i].uuid});
        if (!found) return found.status();
        staged[i].already_present = true;
        staged[i].warnings.clear();
        if (found->size() == 1) {
          staged[i].episode = found->integer(0, 0);
          staged[i].events = static_cast<std::uint64_t>(found->integer(0, 1));
        }
      }
    }
    return staged;
  }

 private:
  std::int64_t server_episode(std::int64_t staged) const {
    auto it = episodes_.find(staged);
    return it != episodes_.end() ? it->second : 0;
  }

  Status load_terms() {
    auto st =
        stage_.prepare("SELECT term, kind, functor, arity, ival, fval, text, key FROM terms ORDER BY term");
    if (!st) return st.status();
    while (st->next()) {
      StagedTerm t;
      t.id = st->column_int(0);
      t.kind = static_cast<int>(st->column_int(1));
      if (!st->column_is_null(2)) t.functor = st->column_text(2);
      t.arity = st->column_int(3);
      if (!st->column_is_null(4)) t.ival = st->column_int(4);
      if (!st->column_is_null(5)) t.fval = st->column_double(5);
      t.text = st->column_text(6);
      const void* blob = sqlite3_column_blob(st->get(), 7);
      t.key.assign(static_cast<const char*>(blob),
                   static_cast<std::size_t>(sqlite3_column_bytes(st->get(), 7)));
      index_[t.id] = terms_.size();
      terms_.push_back(std::move(t));
    }
    CRAMQ_RETURN_IF_ERROR(st->status());
    auto args = stage_.prepare("SELECT term, pos, arg FROM term_args ORDER BY term, pos");
    if (!args) return args.status();
    while (args->next()) terms_[index_.at(args->column_int(0))].args.push_back(args->column_int(2));
    CRAMQ_RETURN_IF_ERROR(args->status());
    auto poses = stage_.prepare("SELECT term, x, y, z, qw, qx, qy, qz FROM term_poses");
    if (!poses) return poses.status();
    while (poses->next()) {
      std::array<double, 7> p{};
      for (int i = 0; i < 7; ++i) p[static_cast<std::size_t>(i)] = poses->column_double(1 + i);
      terms_[index_.at(poses->column_int(0))].pose = p;
    }
    return poses->status();
  }

  int depth_of(StagedTerm& t) {
    if (t.depth >= 0) return t.depth;
    int depth = 0;
    for (std::int64_t arg : t.args) depth = std::max(depth, 1 + depth_of(terms_[index_.at(arg)]));
    t.depth = depth;
    return depth;
  }

  // Maps every staged term to a server term, inserting the missing ones; deepest terms last, so that
  // a compound's arguments have their server ids (and texts) before its key and text are made.
  Status intern_terms() {
    CRAMQ_RETURN_IF_ERROR(load_terms());
    int max_depth = 0;
    for (StagedTerm& t : terms_) max_depth = std::max(max_depth, depth_of(t));
    CRAMQ_RETURN_IF_ERROR(pg_.exec("BEGIN"));
    Status status = pg_.exec(kTermsLock);
    if (status) {
      status = pg_.exec(
          "CREATE TEMPORARY TABLE IF NOT EXISTS cramq_import_keys (idx bigint NOT NULL, key bytea NOT NULL) "
          "ON COMMIT DELETE ROWS");
    }
    for (int depth = 0; status && depth <= max_depth; ++depth) status = intern_level(depth);
    if (status) status = pg_.exec("COMMIT");
    if (!status) pg_.rollback();
    return status;
  }

  Status intern_level(int depth) {
    std::vector<std::size_t> level;
    std::vector<std::string> keys;
    for (std::size_t i = 0; i < terms_.size(); ++i) {
      StagedTerm& t = terms_[i];
      if (t.depth != depth) continue;
      std::string key;
      if (t.kind == static_cast<int>(TermKind::kDesignator)) {
        // ival is the staged episode; the key's second half is the designator's id in its log.
        if (t.key.size() != 17 || !t.ival)
          return Status::internal(path_ + ": staged designator term malformed");
        t.ival = server_episode(*t.ival);
        key = designator_key(*t.ival, read_u64_le(t.key, 9));
      } else if (t.kind == static_cast<int>(TermKind::kCompound)) {
        std::vector<std::int64_t> args;
        for (std::int64_t arg : t.args) args.push_back(server_term_.at(arg));
        key = compound_key(t.functor.value_or(""), args);
      } else {
        key = t.key;
      }
      level.push_back(i);
      keys.push_back(std::move(key));
    }
    if (level.empty()) return Status::ok();
    CRAMQ_RETURN_IF_ERROR(pg_.exec("TRUNCATE cramq_import_keys"));
    CopyWriter keys_copy(pg_);
    CRAMQ_RETURN_IF_ERROR(keys_copy.start("cramq_import_keys", "idx, key"));
    for (std::size_t k = 0; k < keys.size(); ++k) {
      keys_copy.begin_row(2);
      keys_copy.add_int(static_cast<std::int64_t>(k));
      keys_copy.add_text(keys[k]);
    }
    CRAMQ_RETURN_IF_ERROR(keys_copy.finish());
    Result<Rows> found =
        pg_.query("SELECT k.idx, t.term, t.text FROM cramq_import_keys k JOIN terms t ON t.key = k.key");
    if (!found) return found.status();
    std::vector<bool> known(keys.size(), false);
    for (std::size_t r = 0; r < found->size(); ++r) {
      const auto k = static_cast<std::size_t>(found->integer(r, 0));
      known[k] = true;
      const StagedTerm& t = terms_[level[k]];
      server_term_[t.id] = found->integer(r, 1);
      server_text_[t.id] = found->text(r, 2);
    }
    const auto missing = static_cast<std::int64_t>(std::count(known.begin(), known.end(), false));
    if (missing == 0) return Status::ok();
    Result<Rows> ids =
        pg_.query("SELECT nextval('terms_seq') FROM generate_series(1, $1)", {std::to_string(missing)});
    if (!ids) return ids.status();
    CopyWriter terms(pg_);
    CRAMQ_RETURN_IF_ERROR(terms.start("terms", "term, kind, functor, arity, ival, fval, text, key"));
    std::vector<std::size_t> inserted;
    std::size_t next = 0;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      if (known[k]) continue;
      const StagedTerm& t = terms_[level[k]];
      const std::int64_t id = ids->integer(next++, 0);
      std::string text = t.text;
      if (t.kind == static_cast<int>(TermKind::kDesignator)) {
        text = "Desig#" + std::to_string(id);
      } else if (t.kind == static_cast<int>(TermKind::kCompound)) {
        text = quote_atom(t.functor.value_or("")) + "(";
        for (std::size_t a = 0; a < t.args.size(); ++a) {
          if (a) text += ", ";
          text += server_text_.at(t.args[a]);
        }
        text += ")";
      }
      terms.begin_row(8);
      terms.add_int(id);
      terms.add_int(t.kind);
      if (t.functor)
        terms.add_text(*t.functor);
      else
        terms.add_null();
      terms.add_int(t.arity);
      if (t.ival)
        terms.add_int(*t.ival);
      else
        terms.add_null();
      if (t.fval)
        terms.add_double(*t.fval);
      else
        terms.add_null();
      terms.add_text(text);
      terms.add_text(keys[k]);
      server_term_[t.id] = id;
      server_text_[t.id] = std::move(text);
      inserted.push_back(level[k]);
    }
    CRAMQ_RETURN_IF_ERROR(terms.finish());
    CopyWriter args(pg_);
    CRAMQ_RETURN_IF_ERROR(args.start("term_args", "term, pos, arg"));
    for (std::size_t i : inserted) {
      const StagedTerm& t = terms_[i];
      for (std::size_t a = 0; a < t.args.size(); ++a) {
        args.begin_row(3);
        args.add_int(server_term_.at(t.id));
        args.add_int(static_cast<std::int64_t>(a));
        args.add_int(server_term_.at(t.args[a]));
      }
    }
    CRAMQ_RETURN_IF_ERROR(args.finish());
    CopyWriter poses(pg_);
    CRAMQ_RETURN_IF_ERROR(poses.start("term_poses", "term, x, y, z, qw, qx, qy, qz"));
    for (std::size_t i : inserted) {
      const StagedTerm& t = terms_[i];
      if (!t.pose) continue;
      poses.begin_row(8);
      poses.add_int(server_term_.at(t.id));
      for (double v : *t.pose) poses.add_double(v);
    }
    return poses.finish();
  }

  // Server ids for the staged ids of `select`'s first column, in the order of the staged ids.
  Status allocate(const char* select, const char* sequence, std::int64_t staged_episode,
                  std::unordered_map<std::int64_t, std::int64_t>& out) {
    out.clear();
    auto st = stage_.prepare(select);
    if (!st) return st.status();
    st->bind(1, staged_episode);
    std::vector<std::int64_t> staged;
    while (st->next()) staged.push_back(st->column_int(0));
    CRAMQ_RETURN_IF_ERROR(st->status());
    if (staged.empty()) return Status::ok();
    Result<Rows> ids =
        pg_.query(std::string("SELECT nextval('") + sequence + "') FROM generate_series(1, $1)",
                  {std::to_string(staged.size())});
    if (!ids) return ids.status();
    for (std::size_t i = 0; i < staged.size(); ++i) out[staged[i]] = ids->integer(i, 0);
    return Status::ok();
  }

  Result<std::int64_t> mapped(Map map, std::int64_t v, const char* table) const {
    const std::unordered_map<std::int64_t, std::int64_t>* ids = nullptr;
    switch (map) {
      case Map::kEpisode:
        return server_episode(v);
      case Map::kTerm:
        ids = &server_term_;
        break;
      case Map::kTask:
        ids = &tasks_;
        break;
      case Map::kFailure:
        ids = &failures_;
        break;
      default:
        return v;
    }
    auto it = ids->find(v);
    if (it == ids->end()) {
      return Status::internal(path_ + ": staged " + table + " row refers to id " + std::to_string(v) +
                              " that was not copied");
    }
    return it->second;
  }

  Status copy_table(const TableCopy& spec, std::int64_t staged_episode) {
    auto st = stage_.prepare(spec.select);
    if (!st) return st.status();
    st->bind(1, staged_episode);
    const int columns = static_cast<int>(std::strlen(spec.maps));
    CopyWriter copy(pg_);
    CRAMQ_RETURN_IF_ERROR(copy.start(spec.table, spec.columns));
    Status status = Status::ok();
    while (status && st->next()) {
      copy.begin_row(columns);
      for (int c = 0; c < columns; ++c) {
        const Map map = static_cast<Map>(spec.maps[c]);
        if (st->column_is_null(c)) {
          copy.add_null();
        } else if (map == Map::kReal) {
          copy.add_double(st->column_double(c));
        } else if (map == Map::kText) {
          copy.add_text(st->column_text(c));
        } else {
          Result<std::int64_t> v = mapped(map, st->column_int(c), spec.table);
          if (!v) {
            status = v.status();
            break;
          }
          copy.add_int(*v);
        }
      }
    }
    if (status) status = st->status();
    Status finished = copy.finish();
    return status ? finished : status;
  }

  static constexpr const char* kPartitioned[] = {"task_closure",
                                                 "task_status",
                                                 "failure_attributes",
                                                 "failures",
                                                 "tasks",
                                                 "fluents",
                                                 "designator_properties",
                                                 "designator_equates",
                                                 "designator_newest",
                                                 "designator_chain",
                                                 "designator_values",
                                                 "designators",
                                                 "occasions",
                                                 "events",
                                                 "poses",
                                                 "annotations"};

  // false: another importer committed an episode of this UUID first (nothing written).
  Result<bool> copy_episode(std::int64_t staged_episode, bool replace) {
    const std::int64_t episode = server_episode(staged_episode);
    const std::string id = std::to_string(episode);
    CRAMQ_RETURN_IF_ERROR(pg_.exec("BEGIN"));
    if (replace) {
      // The row lock makes a concurrent replace of the same episode wait for this one.
      CRAMQ_RETURN_IF_ERROR(pg_.query("SELECT 1 FROM episodes WHERE episode = $1 FOR UPDATE", {id}).status());
      for (const char* table : kPartitioned) {
        CRAMQ_RETURN_IF_ERROR(
            pg_.query(std::string("DELETE FROM ") + table + " WHERE episode = $1", {id}).status());
      }
      CRAMQ_RETURN_IF_ERROR(pg_.query("DELETE FROM episodes WHERE episode = $1", {id}).status());
    }
    auto row = stage_.prepare(std::string("SELECT ") + kEpisodeColumns + " FROM episodes WHERE episode = ?1");
    if (!row) return row.status();
    row->bind(1, staged_episode);
    if (!row->next()) {
      CRAMQ_RETURN_IF_ERROR(row->status());
      return Status::internal(path_ + ": staged episode " + std::to_string(staged_episode) + " missing");
    }
    std::vector<std::optional<std::string>> values;
    std::string placeholders;
    for (int c = 0; c < 16; ++c) {
      if (c) placeholders += ", ";
      placeholders += "$" + std::to_string(c + 1);
      if (c == 0) {
        values.emplace_back(id);
      } else if (row->column_is_null(c)) {
        values.emplace_back(std::nullopt);
      } else {
        values.emplace_back(row->column_text(c));
      }
    }
    row->reset();
    // A concurrent importer of the same log waits here on the uuid until the other commits; DO NOTHING
    // then returns no row.
    Result<Rows> inserted = pg_.query(std::string("INSERT INTO episodes (") + kEpisodeColumns + ") VALUES (" +
                                          placeholders + ") ON CONFLICT (uuid) DO NOTHING RETURNING episode",
                                      values);
    if (!inserted) return inserted.status();
    if (inserted->size() == 0) {
      pg_.rollback();
      return false;
    }
    CRAMQ_RETURN_IF_ERROR(allocate("SELECT task FROM tasks WHERE episode = ?1 ORDER BY task", "tasks_seq",
                                   staged_episode, tasks_));
    CRAMQ_RETURN_IF_ERROR(allocate("SELECT failure FROM failures WHERE episode = ?1 ORDER BY failure",
                                   "failures_seq", staged_episode, failures_));
    for (const TableCopy& spec : kTables) CRAMQ_RETURN_IF_ERROR(copy_table(spec, staged_episode));
    CRAMQ_RETURN_IF_ERROR(pg_.exec("COMMIT"));
    return true;
  }

  Connection& pg_;
  Database& stage_;
  std::string path_;
  bool replace_;
  std::unordered_map<std::int64_t, std::int64_t> episodes_;  // staged -> server
  std::vector<StagedTerm> terms_;
  std::unordered_map<std::int64_t, std::size_t> index_;  // staged term id -> terms_ index
  std::unordered_map<std::int64_t, std::int64_t> server_term_;
  std::unordered_map<std::int64_t, std::string> server_text_;
  std::unordered_map<std::int64_t, std::int64_t> tasks_;
  std::unordered_map<std::int64_t, std::int64_t> failures_;
};

}  // namespace

Result<std::vector<ImportOutcome>> import_file(Database& db, const std::string& path,
                                               const ImportOptions& opts) {
  if (db.postgres() == nullptr) return Status::internal(path + ": not a PostgreSQL database");
  Result<std::unique_ptr<Database>> stage = Database::create_temporary();
  if (!stage) return stage.status();
  // Scratch: a crash loses nothing the log does not still hold.
  CRAMQ_RETURN_IF_ERROR((*stage)->exec("PRAGMA synchronous = OFF"));
  ImportOptions staged_options = opts;
  staged_options.replace = false;
  Result<std::vector<ImportOutcome>> staged = store::import_file(**stage, path, staged_options);
  if (!staged) return staged.status();
  Copier copier(*db.postgres(), **stage, path, opts.replace);
  Result<std::vector<ImportOutcome>> copied = copier.run(std::move(staged).value());
  if (!copied) {
    db.postgres()->rollback();
    const std::string& message = copied.status().message();
    if (message.rfind(path, 0) == 0) return copied.status();
    return Status(copied.status().code(), path + ": " + message);
  }
  return copied;
}

}  // namespace cramq::store::postgres
