-- cramq database schema, version 4 (PRAGMA user_version = 4). Documented in docs/schema.md.
-- Conventions: times are int64 ns since the episode start; intervals are half-open [t_begin, t_end) and
-- t_end = 9223372036854775807 (kOpenEnd) when the interval never ended. Columns that hold a term
-- (names, goals, outcomes, classes, values, occasions) hold a terms.term id. Tasks, failures and
-- designators have ids unique within the database. A designator IS a term: designators.designator
-- equals the terms.term of its reference term (kind 6).

CREATE TABLE episodes (
  episode        INTEGER PRIMARY KEY,
  uuid           TEXT    NOT NULL UNIQUE,
  name           TEXT    NOT NULL,
  scenario       TEXT,
  wall_start_ns  INTEGER NOT NULL,
  duration_ns    INTEGER NOT NULL,   -- time of the last event
  metadata       TEXT    NOT NULL DEFAULT '{}',
  source_file    TEXT,
  integrity      TEXT    NOT NULL CHECK (integrity IN ('complete', 'truncated', 'damaged')),
  chunks_read    INTEGER NOT NULL DEFAULT 0,
  chunks_dropped INTEGER NOT NULL DEFAULT 0,
  bytes_dropped  INTEGER NOT NULL DEFAULT 0,
  damage         TEXT,               -- the reader's first report ("byte 4096: ..."); NULL: complete
  events         INTEGER NOT NULL DEFAULT 0,
  events_dropped INTEGER NOT NULL DEFAULT 0,
  imported_at    TEXT    NOT NULL
);
CREATE INDEX episodes_by_name ON episodes (name);

CREATE TABLE terms (
  term    INTEGER PRIMARY KEY,
  kind    INTEGER NOT NULL,          -- 1 atom, 2 integer, 3 float, 4 string, 5 compound, 6 designator, 7 pose
  functor TEXT,                      -- atom name, compound functor, string contents
  arity   INTEGER NOT NULL DEFAULT 0,
  ival    INTEGER,                   -- integer value; for a designator, the designator's episode
  fval    REAL,                      -- float value (also set for integers, for arithmetic)
  text    TEXT    NOT NULL,          -- rendered in the paper's notation
  key     BLOB    NOT NULL UNIQUE    -- the hash-cons key (see docs/schema.md)
);
CREATE INDEX terms_by_functor ON terms (functor, arity);

CREATE TABLE term_args (
  term INTEGER NOT NULL,
  pos  INTEGER NOT NULL,             -- 0-based
  arg  INTEGER NOT NULL,
  PRIMARY KEY (term, pos)
) WITHOUT ROWID;
CREATE INDEX term_args_by_arg ON term_args (arg, pos, term);

CREATE TABLE term_poses (
  term INTEGER PRIMARY KEY,
  x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL,
  qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL
);

CREATE TABLE tasks (
  task    INTEGER PRIMARY KEY,
  episode INTEGER NOT NULL,
  log_id  INTEGER NOT NULL,
  parent  INTEGER,                   -- tasks.task; NULL for a top-level task
  name    INTEGER NOT NULL,          -- term (atom)
  goal    INTEGER,                   -- term; NULL for a plain routine
  t_start INTEGER NOT NULL,
  t_end   INTEGER,                   -- NULL: never ended (the log was truncated)
  outcome INTEGER,                   -- term Done / Failed / Evaporated; NULL: unknown
  result  INTEGER,                   -- term; NULL: none
  -- The task's name path from its top-level task, a same-named sibling's index after `#` (from 2, in
  -- start order): `set-table/transport#2/fetch/grasp`; `/`, `#` and `\` in a name are \-escaped.
  -- Unique within the episode and the same on every import of the log. '' only in rows not written by
  -- the importer.
  path    TEXT    NOT NULL DEFAULT '',
  UNIQUE (episode, log_id)
);
CREATE INDEX tasks_by_path ON tasks (path, episode);
-- Subtask(t, child) with t known: the children's goals without reading their rows.
CREATE INDEX tasks_by_parent ON tasks (parent, episode, goal);
CREATE INDEX tasks_top_level ON tasks (episode) WHERE parent IS NULL;
CREATE INDEX tasks_by_goal ON tasks (goal, episode) WHERE goal IS NOT NULL;
CREATE INDEX tasks_by_name ON tasks (name, episode);
CREATE INDEX tasks_by_outcome ON tasks (outcome, goal);

-- Subtask+ as a lookup: one row per (ancestor, descendant) pair with depth >= 1.
CREATE TABLE task_closure (
  ancestor   INTEGER NOT NULL,
  descendant INTEGER NOT NULL,
  depth      INTEGER NOT NULL,
  PRIMARY KEY (ancestor, descendant)
) WITHOUT ROWID;
CREATE INDEX task_closure_by_descendant ON task_closure (descendant, ancestor);

-- TaskStatus(task, status) occasions.
CREATE TABLE task_status (
  task    INTEGER NOT NULL,
  status  INTEGER NOT NULL,          -- term Created / Active / Done / Failed / Evaporated
  t_begin INTEGER NOT NULL,
  t_end   INTEGER NOT NULL,
  PRIMARY KEY (task, t_begin, status)
) WITHOUT ROWID;
CREATE INDEX task_status_by_status ON task_status (status, task);

CREATE TABLE failures (
  failure INTEGER PRIMARY KEY,
  episode INTEGER NOT NULL,
  log_id  INTEGER NOT NULL,
  task    INTEGER NOT NULL,          -- tasks.task that raised it
  class   INTEGER NOT NULL,          -- term (atom)
  t       INTEGER NOT NULL,
  UNIQUE (episode, log_id)
);
CREATE INDEX failures_by_task ON failures (task);
CREATE INDEX failures_by_class ON failures (class, episode);

CREATE TABLE failure_attributes (
  failure INTEGER NOT NULL,
  name    INTEGER NOT NULL,          -- term (atom)
  value   INTEGER NOT NULL,          -- term
  PRIMARY KEY (failure, name)
) WITHOUT ROWID;

CREATE TABLE fluents (
  episode INTEGER NOT NULL,
  fluent  INTEGER NOT NULL,          -- term (atom): the fluent's name
  value   INTEGER NOT NULL,          -- term
  t_begin INTEGER NOT NULL,
  t_end   INTEGER NOT NULL,
  PRIMARY KEY (episode, fluent, t_begin)
) WITHOUT ROWID;
CREATE INDEX fluents_by_value ON fluents (value, episode);

CREATE TABLE designators (
  designator INTEGER PRIMARY KEY,    -- = terms.term of the designator's reference term
  episode    INTEGER NOT NULL,
  log_id     INTEGER NOT NULL,
  type       TEXT    NOT NULL CHECK (type IN ('object', 'location', 'action')),
  t_created  INTEGER NOT NULL,
  UNIQUE (episode, log_id)
);

-- The properties in a designator's own description, as intervals.
CREATE TABLE designator_properties (
  designator INTEGER NOT NULL,
  property   INTEGER NOT NULL,       -- term, e.g. Color(Green)
  t_begin    INTEGER NOT NULL,
  t_end      INTEGER NOT NULL,
  PRIMARY KEY (designator, property, t_begin)
) WITHOUT ROWID;
CREATE INDEX designator_properties_by_property ON designator_properties (property, designator);

CREATE TABLE designator_equates (
  designator INTEGER NOT NULL,       -- the newer description
  previous   INTEGER NOT NULL,
  t          INTEGER NOT NULL,
  PRIMARY KEY (designator, previous)
) WITHOUT ROWID;
CREATE INDEX designator_equates_by_previous ON designator_equates (previous);

-- For each designator d: during [t_begin, t_end) the newest description in d's equate chain is
-- `newest` (design.md: "a query about d sees the newest description in its equate chain as of t").
-- Every designator has at least the row (d, d, t_created, ...).
CREATE TABLE designator_newest (
  designator INTEGER NOT NULL,
  newest     INTEGER NOT NULL,
  t_begin    INTEGER NOT NULL,
  t_end      INTEGER NOT NULL,
  PRIMARY KEY (designator, t_begin)
) WITHOUT ROWID;
-- DesignatorPropertyAt(d, p, t) with p bound and d free goes property -> description -> designators whose
-- newest it is.
CREATE INDEX designator_newest_by_newest ON designator_newest (newest, t_begin);

-- DesignatorEqual: every pair in one equate chain (reflexive, symmetric), with the time both were equal.
CREATE TABLE designator_chain (
  designator INTEGER NOT NULL,
  member     INTEGER NOT NULL,
  t_from     INTEGER NOT NULL,
  PRIMARY KEY (designator, member)
) WITHOUT ROWID;

CREATE TABLE designator_values (
  designator INTEGER NOT NULL,
  episode    INTEGER NOT NULL,       -- the designator's (designators.episode), for the value index
  value      INTEGER NOT NULL,       -- term: an object atom, a pose term, ...
  t_begin    INTEGER NOT NULL,
  t_end      INTEGER NOT NULL,       -- until the next resolution of the same designator
  PRIMARY KEY (designator, t_begin)
) WITHOUT ROWID;
-- DesignatorValueAt(d, Cup1, t) in an episode: one seek. An object atom is a value in every episode,
-- so an index by value alone would visit all of them.
CREATE INDEX designator_values_by_value ON designator_values (value, episode);

CREATE TABLE occasions (
  episode INTEGER NOT NULL,
  term    INTEGER NOT NULL,          -- the occasion: Loc(Cup1, Table), ObjectInHand(Cup1), ...
  t_begin INTEGER NOT NULL,
  t_end   INTEGER NOT NULL,
  PRIMARY KEY (term, episode, t_begin)
) WITHOUT ROWID;
CREATE INDEX occasions_by_episode ON occasions (episode, t_begin);

-- The share of rows of each value in the indexed columns of few values (tasks.outcome, tasks.name,
-- task_status.status, failures.class, ...), rewritten by every import. SQLite's own statistics hold
-- the mean per column only; the query engine passes a constant's share to the planner.
CREATE TABLE column_values (
  tbl   TEXT    NOT NULL,
  col   TEXT    NOT NULL,
  value INTEGER NOT NULL,            -- a term id
  rows  INTEGER NOT NULL,
  share REAL    NOT NULL,            -- rows / the table's rows
  PRIMARY KEY (tbl, col, value)
) WITHOUT ROWID;

-- Per term shape (a compound's functor/arity and its first argument's, '' and 0 when that is not a
-- compound): how many terms, task goals and occasions have it, and the longest closed occasion of
-- it. Rewritten by every import; the query compiler's planning pass estimates a term pattern's rows
-- from it (Achieve(ObjectInHand(o)) is an Achieve/1 term over ObjectInHand/1; docs/query-language.md).
CREATE TABLE term_shapes (
  functor       TEXT    NOT NULL,
  arity         INTEGER NOT NULL,
  inner_functor TEXT    NOT NULL,
  inner_arity   INTEGER NOT NULL,
  terms         INTEGER NOT NULL,
  goal_tasks    INTEGER NOT NULL,    -- tasks whose goal has this shape
  occasions     INTEGER NOT NULL,    -- occasion intervals of terms of this shape
  max_duration  INTEGER NOT NULL,    -- ns, over the closed occasion intervals (0 without one)
  PRIMARY KEY (functor, arity, inner_functor, inner_arity)
) WITHOUT ROWID;

CREATE TABLE events (
  episode INTEGER NOT NULL,
  term    INTEGER NOT NULL,          -- the event: PickUp(Cup1), LocChange(Robot), ...
  t       INTEGER NOT NULL
);
CREATE INDEX events_by_term ON events (term, episode, t);
CREATE INDEX events_by_episode ON events (episode, t);

-- Pose samples, in blocks of up to 64 consecutive samples of one frame (src/store/pose_block.h has
-- the encoding of `data`). Sample i of a frame holds during [t_i, t_{i+1}); a block's last sample until
-- `t_end` (the next block's first time, or kOpenEnd for the frame's last sample). Blocks of one frame
-- do not overlap in time. Queries read the samples one row each through the `poses` virtual table
-- (include/cramq/store/pose_samples.h): pose, episode, frame, t, t_end, x, y, z, qw, qx, qy, qz, where
-- pose = block * 64 + index. `Holds(Loc(Robot, p), t)` is one seek on pose_blocks_by_frame_time.
CREATE TABLE pose_blocks (
  block   INTEGER PRIMARY KEY,
  episode INTEGER NOT NULL,
  frame   INTEGER NOT NULL,          -- term (atom): Robot, Cup1, ...
  t_first INTEGER NOT NULL,          -- the first sample's time
  t_last  INTEGER NOT NULL,          -- the last sample's time
  t_end   INTEGER NOT NULL,          -- when the last sample stops holding
  samples INTEGER NOT NULL,          -- 1..64
  data    BLOB NOT NULL
);
CREATE INDEX pose_blocks_by_frame_time ON pose_blocks (episode, frame, t_first);

CREATE TABLE annotations (
  episode INTEGER NOT NULL,
  key     TEXT    NOT NULL,
  text    TEXT    NOT NULL,
  t       INTEGER NOT NULL
);
CREATE INDEX annotations_by_episode ON annotations (episode, t);
