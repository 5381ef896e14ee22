// The `poses` virtual table over pose_blocks (include/cramq/store/pose_samples.h). An eponymous-only
// module: it exists in every connection it is attached to, without a CREATE VIRTUAL TABLE in the file.
#include <sqlite3.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "cramq/store/pose_samples.h"
#include "pose_block.h"

namespace cramq::store {

namespace {

constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();

enum Column { kPose, kEpisode, kFrame, kT, kTEnd, kFirstValue };

constexpr const char* kDeclaration =
    "CREATE TABLE x(pose INTEGER, episode INTEGER, frame INTEGER, t INTEGER, t_end INTEGER, x REAL, y REAL, "
    "z REAL, qw REAL, qx REAL, qy REAL, qz REAL)";
constexpr const char* kBlockColumns =
    "SELECT block, episode, frame, t_first, t_end, samples, data FROM pose_blocks";

// idxNum bits.
constexpr int kOrdered = 1;     // rows in (episode, frame, t) order
constexpr int kDescending = 2;  // rows of one episode and frame, latest first

// idxStr holds one role per xFilter argument: the id, episode, frame, a comparison of t (time_role),
// or a lower bound on t_end.
constexpr char kRoleId = 'i';
constexpr char kRoleEpisode = 'e';
constexpr char kRoleFrame = 'f';
constexpr char kRoleEndAfter = 'n';    // t_end > v
constexpr char kRoleEndAtLeast = 'm';  // t_end >= v

char time_role(unsigned char op) {
  switch (op) {
    case SQLITE_INDEX_CONSTRAINT_LT:
      return '<';
    case SQLITE_INDEX_CONSTRAINT_LE:
      return 'l';
    case SQLITE_INDEX_CONSTRAINT_GT:
      return '>';
    case SQLITE_INDEX_CONSTRAINT_GE:
      return 'g';
    case SQLITE_INDEX_CONSTRAINT_EQ:
      return '=';
    default:
      return 0;
  }
}

struct PoseTable : sqlite3_vtab {
  PoseTable() : sqlite3_vtab{} {}
  PoseTable(const PoseTable&) = delete;
  PoseTable& operator=(const PoseTable&) = delete;
  ~PoseTable() {
    for (auto& [sql, statements] : idle)
      for (sqlite3_stmt* s : statements) sqlite3_finalize(s);
  }

  // A prepared statement of `sql` for one cursor's use; given back with give().
  sqlite3_stmt* take(const std::string& sql, int& rc) {
    auto it = idle.find(sql);
    if (it != idle.end() && !it->second.empty()) {
      sqlite3_stmt* s = it->second.back();
      it->second.pop_back();
      return s;
    }
    sqlite3_stmt* s = nullptr;
    rc = sqlite3_prepare_v3(db, sql.c_str(), -1, SQLITE_PREPARE_PERSISTENT, &s, nullptr);
    if (rc != SQLITE_OK) fail(sqlite3_errmsg(db));
    return s;
  }
  void give(sqlite3_stmt* s) {
    if (s == nullptr) return;
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
    idle[sqlite3_sql(s)].push_back(s);
  }
  void fail(const std::string& message) {
    sqlite3_free(zErrMsg);
    zErrMsg = sqlite3_mprintf("%s", message.c_str());
  }

  sqlite3* db = nullptr;
  // Row estimates for the planner, from sqlite_stat1 when the import's statistics are there.
  double samples = 1e6;
  double samples_per_episode = 1e4;
  double samples_per_frame = 2.5e3;
  std::map<std::string, std::vector<sqlite3_stmt*>> idle;
};

struct PoseCursor : sqlite3_vtab_cursor {
  PoseCursor() : sqlite3_vtab_cursor{} {}

  PoseTable& table() const { return *static_cast<PoseTable*>(pVtab); }
  void release() {
    table().give(blocks);
    blocks = nullptr;
  }

  sqlite3_stmt* blocks = nullptr;  // the block rows, from the table's pool
  bool by_id = false;
  std::int64_t wanted = 0;  // by_id: the sample's index in its block
  bool descending = false;
  std::int64_t lo = kMin, hi = kMax;
  std::int64_t end_lo = kMin;  // t_end >= end_lo
  bool eof = true;
  bool have_block = false;
  std::int64_t block = 0, episode = 0, frame = 0, block_t_end = 0;
  std::vector<PoseBlockSample> samples;
  std::int64_t index = 0;
};

// An argument as an int64 (numeric affinity, like the column's), or false when no integer equals it.
bool exact_integer(sqlite3_value* v, std::int64_t& out) {
  switch (sqlite3_value_numeric_type(v)) {
    case SQLITE_INTEGER:
      out = sqlite3_value_int64(v);
      return true;
    case SQLITE_FLOAT: {
      const double d = sqlite3_value_double(v);
      if (!(d >= -9223372036854775808.0 && d < 9223372036854775808.0) || d != std::floor(d)) return false;
      out = static_cast<std::int64_t>(d);
      return true;
    }
    default:
      return false;
  }
}

// Narrows [lo, hi] by `t OP v`; false when no integer t satisfies it. SQLite orders NULL below
// everything and never matches it, numbers below text and blobs.
bool narrow(char role, sqlite3_value* v, std::int64_t& lo, std::int64_t& hi) {
  const int type = sqlite3_value_numeric_type(v);
  if (type == SQLITE_NULL) return false;
  if (type == SQLITE_TEXT || type == SQLITE_BLOB) return role == '<' || role == 'l';
  std::int64_t below = kMax, above = kMin;  // t <= below, t >= above
  if (type == SQLITE_INTEGER) {
    const std::int64_t x = sqlite3_value_int64(v);
    switch (role) {
      case '<':
        if (x == kMin) return false;
        below = x - 1;
        break;
      case 'l':
        below = x;
        break;
      case '>':
        if (x == kMax) return false;
        above = x + 1;
        break;
      case 'g':
        above = x;
        break;
      default:
        below = above = x;
    }
  } else {
    const double d = sqlite3_value_double(v);
    if (std::isnan(d)) return false;
    auto clamp = [](double x) {
      if (x >= 9223372036854775807.0) return kMax;
      if (x <= -9223372036854775808.0) return kMin;
      return static_cast<std::int64_t>(x);
    };
    const double f = std::floor(d), c = std::ceil(d);
    switch (role) {
      case '<':
        if (c <= -9223372036854775808.0) return false;
        below = c > 9223372036854775807.0 ? kMax : clamp(c) - 1;
        break;
      case 'l':
        if (f < -9223372036854775808.0) return false;
        below = clamp(f);
        break;
      case '>':
        if (f >= 9223372036854775807.0) return false;
        above = f < -9223372036854775808.0 ? kMin : clamp(f) + 1;
        break;
      case 'g':
        if (c > 9223372036854775807.0) return false;
        above = clamp(c);
        break;
      default:
        if (d != f || f < -9223372036854775808.0 || f >= 9223372036854775808.0) return false;
        below = above = clamp(f);
    }
  }
  lo = std::max(lo, above);
  hi = std::min(hi, below);
  return lo <= hi;
}

int step_error(PoseCursor& c, int rc) {
  c.table().fail(sqlite3_errmsg(c.table().db));
  c.eof = true;
  return rc;
}

// Reads the next row of the block statement into the cursor; eof when there is none.
int load_block(PoseCursor& c) {
  const int rc = sqlite3_step(c.blocks);
  if (rc == SQLITE_DONE) {
    c.eof = true;
    c.have_block = false;
    return SQLITE_OK;
  }
  if (rc != SQLITE_ROW) return step_error(c, rc);
  c.block = sqlite3_column_int64(c.blocks, 0);
  c.episode = sqlite3_column_int64(c.blocks, 1);
  c.frame = sqlite3_column_int64(c.blocks, 2);
  const std::int64_t t_first = sqlite3_column_int64(c.blocks, 3);
  c.block_t_end = sqlite3_column_int64(c.blocks, 4);
  const std::int64_t count = sqlite3_column_int64(c.blocks, 5);
  const void* data = sqlite3_column_blob(c.blocks, 6);
  const auto bytes = static_cast<std::size_t>(sqlite3_column_bytes(c.blocks, 6));
  Status decoded = decode_pose_block(std::string_view(static_cast<const char*>(data), data ? bytes : 0),
                                     count, t_first, c.samples);
  if (!decoded) {
    c.table().fail(decoded.message() + " (pose_blocks row " + std::to_string(c.block) + ")");
    c.eof = true;
    return SQLITE_CORRUPT_VTAB;
  }
  c.have_block = true;
  c.index = c.descending ? static_cast<std::int64_t>(c.samples.size()) - 1 : 0;
  return SQLITE_OK;
}

// From the cursor's index on, in its direction, the first sample in [lo, hi]; later blocks as needed.
int settle(PoseCursor& c) {
  while (!c.eof) {
    const auto n = static_cast<std::int64_t>(c.samples.size());
    while (c.index >= 0 && c.index < n) {
      const auto i = static_cast<std::size_t>(c.index);
      const std::int64_t t = c.samples[i].t;
      const std::int64_t t_end = i + 1 < c.samples.size() ? c.samples[i + 1].t : c.block_t_end;
      if (t >= c.lo && t <= c.hi && t_end >= c.end_lo) return SQLITE_OK;
      // Samples of a block are in time order, and so are their ends: past the range in the direction
      // of travel, none follows.
      if (c.descending ? t < c.lo || t_end < c.end_lo : t > c.hi) break;
      c.index += c.descending ? -1 : 1;
    }
    const int rc = load_block(c);
    if (rc != SQLITE_OK) return rc;
  }
  return SQLITE_OK;
}

int x_connect(sqlite3* db, void*, int, const char* const*, sqlite3_vtab** out, char** error) {
  const int rc = sqlite3_declare_vtab(db, kDeclaration);
  if (rc != SQLITE_OK) {
    *error = sqlite3_mprintf("poses: %s", sqlite3_errmsg(db));
    return rc;
  }
  sqlite3_vtab_config(db, SQLITE_VTAB_INNOCUOUS);
  auto* table = new PoseTable;
  table->db = db;
  // "blocks per-episode per-frame per-t_first" (the import's ANALYZE); a file without them keeps the
  // defaults.
  sqlite3_stmt* stat = nullptr;
  if (sqlite3_prepare_v2(db,
                         "SELECT stat FROM sqlite_stat1 WHERE tbl = 'pose_blocks' AND idx = "
                         "'pose_blocks_by_frame_time'",
                         -1, &stat, nullptr) == SQLITE_OK &&
      sqlite3_step(stat) == SQLITE_ROW) {
    double blocks = 0, per_episode = 0, per_frame = 0;
    const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stat, 0));
    if (text != nullptr && std::sscanf(text, "%lf %lf %lf", &blocks, &per_episode, &per_frame) == 3) {
      const auto samples = static_cast<double>(kPoseBlockSamples);
      table->samples = std::max(1.0, blocks * samples);
      table->samples_per_episode = std::max(1.0, per_episode * samples);
      table->samples_per_frame = std::max(1.0, per_frame * samples);
    }
  }
  sqlite3_finalize(stat);
  *out = table;
  return SQLITE_OK;
}

int x_disconnect(sqlite3_vtab* vtab) {
  delete static_cast<PoseTable*>(vtab);
  return SQLITE_OK;
}

// Whether the requested ORDER BY is the order the cursor produces: (episode, frame, t) ascending with
// the columns fixed by `=` left out, or t descending when episode and frame are both fixed.
int order_plan(const sqlite3_index_info* info, bool episode_fixed, bool frame_fixed) {
  if (info->nOrderBy == 0) return 0;
  std::vector<int> sequence;
  if (!episode_fixed) sequence.push_back(kEpisode);
  if (!frame_fixed) sequence.push_back(kFrame);
  sequence.push_back(kT);
  std::size_t next = 0;
  int direction = -1;
  for (int i = 0; i < info->nOrderBy; ++i) {
    const auto& term = info->aOrderBy[i];
    if ((term.iColumn == kEpisode && episode_fixed) || (term.iColumn == kFrame && frame_fixed)) continue;
    if (next >= sequence.size() || term.iColumn != sequence[next]) return 0;
    if (direction != -1 && direction != term.desc) return 0;
    direction = term.desc;
    ++next;
  }
  if (direction == 1) return sequence.front() == kT ? kDescending : 0;
  return kOrdered;
}

int x_best_index(sqlite3_vtab* vtab, sqlite3_index_info* info) {
  const auto& table = *static_cast<PoseTable*>(vtab);
  int id = -1, episode = -1, frame = -1;
  std::vector<int> times, ends;
  for (int i = 0; i < info->nConstraint; ++i) {
    const auto& c = info->aConstraint[i];
    if (!c.usable) continue;
    const bool eq = c.op == SQLITE_INDEX_CONSTRAINT_EQ;
    if ((c.iColumn == kPose || c.iColumn == -1) && eq) {
      if (id < 0) id = i;
    } else if (c.iColumn == kEpisode && eq) {
      if (episode < 0) episode = i;
    } else if (c.iColumn == kFrame && eq) {
      if (frame < 0) frame = i;
    } else if (c.iColumn == kT && time_role(c.op) != 0) {
      times.push_back(i);
    } else if (c.iColumn == kTEnd &&
               (c.op == SQLITE_INDEX_CONSTRAINT_GT || c.op == SQLITE_INDEX_CONSTRAINT_GE)) {
      ends.push_back(i);
    }
  }
  std::string roles;
  auto use = [&](int i, char role) {
    info->aConstraintUsage[i].argvIndex = static_cast<int>(roles.size()) + 1;
    info->aConstraintUsage[i].omit = 1;  // the cursor checks it exactly
    roles += role;
  };
  if (id >= 0) {
    use(id, kRoleId);
    info->idxFlags = SQLITE_INDEX_SCAN_UNIQUE;
    info->estimatedRows = 1;
    info->estimatedCost = 1;
  } else {
    // An IN list is looped by SQLite, one xFilter per value: the rows are then not in one order.
    bool in_list = false;
    if (episode >= 0) {
      use(episode, kRoleEpisode);
      in_list |= sqlite3_vtab_in(info, episode, -1) != 0;
    }
    if (frame >= 0) {
      use(frame, kRoleFrame);
      in_list |= sqlite3_vtab_in(info, frame, -1) != 0;
    }
    bool lower = false, upper = false, exact = false;
    for (int i : times) {
      const char role = time_role(info->aConstraint[i].op);
      use(i, role);
      lower |= role == '>' || role == 'g';
      upper |= role == '<' || role == 'l';
      exact |= role == '=';
    }
    for (int i : ends)
      use(i, info->aConstraint[i].op == SQLITE_INDEX_CONSTRAINT_GT ? kRoleEndAfter : kRoleEndAtLeast);
    double rows = table.samples;
    if (episode >= 0) rows = table.samples_per_episode;
    if (frame >= 0) rows = episode >= 0 ? table.samples_per_frame : rows / 4;
    if (exact) {
      rows = std::min(rows, 2.0);
    } else if (upper && !ends.empty()) {
      // The sample holding a time, in each frame.
      rows = std::max(1.0, rows / std::max(1.0, table.samples_per_frame));
    } else if (lower && upper) {
      rows = std::max(1.0, rows / 16);
    } else if (lower || upper) {
      rows = std::max(1.0, rows / 2);
    }
    info->estimatedRows = static_cast<sqlite3_int64>(rows);
    info->estimatedCost = rows + (roles.empty() ? 0 : 10);
    if (!in_list) {
      info->idxNum = order_plan(info, episode >= 0, frame >= 0);
      info->orderByConsumed = info->idxNum != 0;
    }
  }
  info->idxStr = sqlite3_mprintf("%s", roles.c_str());
  info->needToFreeIdxStr = 1;
  return SQLITE_OK;
}

int x_open(sqlite3_vtab*, sqlite3_vtab_cursor** out) {
  *out = new PoseCursor;
  return SQLITE_OK;
}

int x_close(sqlite3_vtab_cursor* cursor) {
  auto* c = static_cast<PoseCursor*>(cursor);
  c->release();
  delete c;
  return SQLITE_OK;
}

int x_filter(sqlite3_vtab_cursor* cursor, int plan, const char* roles, int argc, sqlite3_value** argv) {
  auto& c = *static_cast<PoseCursor*>(cursor);
  c.release();
  c.eof = true;
  c.have_block = false;
  c.by_id = false;
  c.descending = (plan & kDescending) != 0;
  c.lo = kMin;
  c.hi = kMax;
  c.end_lo = kMin;
  std::int64_t id = 0, episode = 0, frame = 0;
  bool has_episode = false, has_frame = false;
  const std::string role_text = roles != nullptr ? roles : "";
  for (int i = 0; i < argc && i < static_cast<int>(role_text.size()); ++i) {
    const char role = role_text[static_cast<std::size_t>(i)];
    if (role == kRoleId) {
      if (!exact_integer(argv[i], id) || id < 0) return SQLITE_OK;
      c.by_id = true;
    } else if (role == kRoleEpisode) {
      if (!exact_integer(argv[i], episode)) return SQLITE_OK;
      has_episode = true;
    } else if (role == kRoleFrame) {
      if (!exact_integer(argv[i], frame)) return SQLITE_OK;
      has_frame = true;
    } else if (role == kRoleEndAfter || role == kRoleEndAtLeast) {
      std::int64_t unbounded = kMax;
      if (!narrow(role == kRoleEndAfter ? '>' : 'g', argv[i], c.end_lo, unbounded)) return SQLITE_OK;
    } else if (!narrow(role, argv[i], c.lo, c.hi)) {
      return SQLITE_OK;
    }
  }
  std::string sql = kBlockColumns;
  std::int64_t from = kMin;
  if (c.by_id) {
    sql += " WHERE block = ?1";
  } else {
    sql += " WHERE 1";
    if (has_episode) sql += " AND episode = ?1";
    if (has_frame) sql += " AND frame = ?2";
    if (c.hi != kMax) sql += " AND t_first <= ?4";
    // A block's t_end is its last sample's, the latest of its samples' ends.
    if (c.end_lo != kMin) sql += " AND t_end >= ?5";
    // The earliest time a wanted sample may hold at: lo, or just before end_lo.
    from = std::max(c.lo, c.end_lo == kMin ? kMin : c.end_lo - 1);
    if (from != kMin && has_episode && has_frame) {
      // Blocks of one frame do not overlap in time: the block holding `from` is the last one starting
      // at or before it, and every block after it starts later.
      sql +=
          " AND t_first >= coalesce((SELECT max(t_first) FROM pose_blocks WHERE episode = ?1 AND frame = ?2 "
          "AND t_first <= ?3), ?3)";
    } else if (c.lo != kMin) {
      sql += " AND t_last >= ?6";
    }
    if (c.descending) {
      sql += " ORDER BY t_first DESC";
    } else if (plan & kOrdered) {
      sql += " ORDER BY episode, frame, t_first";
    }
  }
  int rc = SQLITE_OK;
  c.blocks = c.table().take(sql, rc);
  if (c.blocks == nullptr) return rc;
  if (c.by_id) {
    sqlite3_bind_int64(c.blocks, 1, id / kPoseBlockSamples);
    c.wanted = id % kPoseBlockSamples;
  } else {
    if (has_episode) sqlite3_bind_int64(c.blocks, 1, episode);
    if (has_frame) sqlite3_bind_int64(c.blocks, 2, frame);
    if (from != kMin) sqlite3_bind_int64(c.blocks, 3, from);
    if (c.lo != kMin) sqlite3_bind_int64(c.blocks, 6, c.lo);
    if (c.hi != kMax) sqlite3_bind_int64(c.blocks, 4, c.hi);
    if (c.end_lo != kMin) sqlite3_bind_int64(c.blocks, 5, c.end_lo);
  }
  c.eof = false;
  rc = load_block(c);
  if (rc != SQLITE_OK || c.eof) return rc;
  if (c.by_id) {
    if (c.wanted >= static_cast<std::int64_t>(c.samples.size())) c.eof = true;
    c.index = c.wanted;
    return SQLITE_OK;
  }
  return settle(c);
}

int x_next(sqlite3_vtab_cursor* cursor) {
  auto& c = *static_cast<PoseCursor*>(cursor);
  if (c.by_id) {
    c.eof = true;
    return SQLITE_OK;
  }
  c.index += c.descending ? -1 : 1;
  return settle(c);
}

int x_eof(sqlite3_vtab_cursor* cursor) {
  return static_cast<PoseCursor*>(cursor)->eof ? 1 : 0;
}

int x_column(sqlite3_vtab_cursor* cursor, sqlite3_context* context, int column) {
  const auto& c = *static_cast<PoseCursor*>(cursor);
  const auto i = static_cast<std::size_t>(c.index);
  const PoseBlockSample& s = c.samples[i];
  switch (column) {
    case kPose:
      sqlite3_result_int64(context, pose_id(c.block, c.index));
      break;
    case kEpisode:
      sqlite3_result_int64(context, c.episode);
      break;
    case kFrame:
      sqlite3_result_int64(context, c.frame);
      break;
    case kT:
      sqlite3_result_int64(context, s.t);
      break;
    case kTEnd:
      // Sample i holds until sample i + 1; the block's last until the block's t_end.
      sqlite3_result_int64(context, i + 1 < c.samples.size() ? c.samples[i + 1].t : c.block_t_end);
      break;
    default:
      sqlite3_result_double(context, s.value[static_cast<std::size_t>(column - kFirstValue)]);
  }
  return SQLITE_OK;
}

int x_rowid(sqlite3_vtab_cursor* cursor, sqlite3_int64* rowid) {
  const auto& c = *static_cast<PoseCursor*>(cursor);
  *rowid = pose_id(c.block, c.index);
  return SQLITE_OK;
}

// INSERT of one sample (a block of its own). The importer writes pose_blocks directly.
int x_update(sqlite3_vtab* vtab, int argc, sqlite3_value** argv, sqlite3_int64* rowid) {
  auto& table = *static_cast<PoseTable*>(vtab);
  if (argc == 1 || sqlite3_value_type(argv[0]) != SQLITE_NULL) {
    table.fail("poses: samples cannot be updated or deleted here; delete from pose_blocks by episode");
    return SQLITE_ERROR;
  }
  if (sqlite3_value_type(argv[1]) != SQLITE_NULL || sqlite3_value_type(argv[2 + kPose]) != SQLITE_NULL) {
    table.fail("poses: pose ids are assigned by the table; insert without `pose`");
    return SQLITE_ERROR;
  }
  static const char* const kNames[] = {"pose", "episode", "frame", "t",  "t_end", "x",
                                       "y",    "z",       "qw",    "qx", "qy",    "qz"};
  std::int64_t ints[kFirstValue] = {};
  PoseBlockSample sample;
  for (int column = kEpisode; column < 12; ++column) {
    sqlite3_value* v = argv[2 + column];
    if (sqlite3_value_type(v) == SQLITE_NULL) {
      table.fail(std::string("NOT NULL constraint failed: poses.") + kNames[column]);
      return SQLITE_CONSTRAINT_NOTNULL;
    }
    if (column < kFirstValue) {
      if (!exact_integer(v, ints[column])) {
        table.fail(std::string("poses.") + kNames[column] + ": not an integer");
        return SQLITE_MISMATCH;
      }
    } else {
      const int type = sqlite3_value_numeric_type(v);
      if (type != SQLITE_INTEGER && type != SQLITE_FLOAT) {
        table.fail(std::string("poses.") + kNames[column] + ": not a number");
        return SQLITE_MISMATCH;
      }
      sample.value[static_cast<std::size_t>(column - kFirstValue)] = sqlite3_value_double(v);
    }
  }
  sample.t = ints[kT];
  std::string data;
  encode_pose_block(std::span<const PoseBlockSample>(&sample, 1), data);
  int rc = SQLITE_OK;
  sqlite3_stmt* insert = table.take(
      "INSERT INTO pose_blocks (episode, frame, t_first, t_last, t_end, samples, data) VALUES (?1, ?2, ?3, "
      "?3, "
      "?4, 1, ?5)",
      rc);
  if (insert == nullptr) return rc;
  sqlite3_bind_int64(insert, 1, ints[kEpisode]);
  sqlite3_bind_int64(insert, 2, ints[kFrame]);
  sqlite3_bind_int64(insert, 3, ints[kT]);
  sqlite3_bind_int64(insert, 4, ints[kTEnd]);
  sqlite3_bind_blob(insert, 5, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
  rc = sqlite3_step(insert);
  if (rc != SQLITE_DONE) {
    table.fail(sqlite3_errmsg(table.db));
    table.give(insert);
    return rc;
  }
  table.give(insert);
  *rowid = pose_id(sqlite3_last_insert_rowid(table.db), 0);
  return SQLITE_OK;
}

const sqlite3_module kModule = {
    /* iVersion */ 1,
    /* xCreate (eponymous only) */ nullptr,
    x_connect,
    x_best_index,
    x_disconnect,
    x_disconnect,
    x_open,
    x_close,
    x_filter,
    x_next,
    x_eof,
    x_column,
    x_rowid,
    x_update,
    /* xBegin */ nullptr,
    /* xSync */ nullptr,
    /* xCommit */ nullptr,
    /* xRollback */ nullptr,
    /* xFindFunction */ nullptr,
    /* xRename */ nullptr,
    /* xSavepoint */ nullptr,
    /* xRelease */ nullptr,
    /* xRollbackTo */ nullptr,
    /* xShadowName */ nullptr,
};

}  // namespace

Status attach_pose_samples(sqlite3* connection) {
  // Registering a module again would drop the table already connected under it: attach once.
  sqlite3_stmt* probe = nullptr;
  const bool attached =
      sqlite3_prepare_v2(connection, "SELECT pose FROM poses LIMIT 0", -1, &probe, nullptr) == SQLITE_OK;
  sqlite3_finalize(probe);
  probe = nullptr;
  if (attached) return Status::ok();
  if (sqlite3_create_module_v2(connection, "poses", &kModule, nullptr, nullptr) != SQLITE_OK)
    return Status::internal(std::string("attaching the poses table: ") + sqlite3_errmsg(connection));
  // Connected now, before an authorizer is set (the query engine's denies the schema write that
  // declaring a virtual table compiles); SQLite keeps an eponymous table until the connection closes.
  if (sqlite3_prepare_v2(connection, "SELECT pose FROM poses LIMIT 0", -1, &probe, nullptr) != SQLITE_OK)
    return Status::internal(std::string("attaching the poses table: ") + sqlite3_errmsg(connection));
  sqlite3_finalize(probe);
  return Status::ok();
}

}  // namespace cramq::store
