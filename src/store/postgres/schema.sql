-- cramq database schema in PostgreSQL, version 3 (the row of cramq_schema_version). Documented in
-- docs/postgresql.md; the tables and columns are src/store/schema.sql's (SQLite), with types
-- bigint / double precision / text / bytea. Every table of one episode's rows is partitioned by
-- episode (PARTITION BY HASH, partitions created by postgres/schema.cpp); the tables that SQLite reaches
-- in one join (task_status -> tasks, ...) carry an `episode` column of their own here, because a
-- partitioned table's keys must contain its partition key. The term tables, episodes and the planner's
-- statistics are shared by all episodes and not partitioned.

CREATE TABLE cramq_schema_version (version integer NOT NULL);

CREATE SEQUENCE episodes_seq;
CREATE SEQUENCE terms_seq;
CREATE SEQUENCE tasks_seq;
CREATE SEQUENCE failures_seq;
CREATE SEQUENCE poses_seq CACHE 1000;

CREATE TABLE episodes (
  episode        bigint PRIMARY KEY,
  uuid           text   NOT NULL UNIQUE,
  name           text   NOT NULL,
  scenario       text,
  wall_start_ns  bigint NOT NULL,
  duration_ns    bigint NOT NULL,
  metadata       text   NOT NULL DEFAULT '{}',
  source_file    text,
  integrity      text   NOT NULL CHECK (integrity IN ('complete', 'truncated', 'damaged')),
  chunks_read    bigint NOT NULL DEFAULT 0,
  chunks_dropped bigint NOT NULL DEFAULT 0,
  bytes_dropped  bigint NOT NULL DEFAULT 0,
  damage         text,
  events         bigint NOT NULL DEFAULT 0,
  events_dropped bigint NOT NULL DEFAULT 0,
  imported_at    text   NOT NULL
);
CREATE INDEX episodes_by_name ON episodes (name);

CREATE TABLE terms (
  term    bigint PRIMARY KEY,
  kind    bigint NOT NULL,
  functor text,
  arity   bigint NOT NULL DEFAULT 0,
  ival    bigint,
  fval    double precision,
  text    text   NOT NULL,
  key     bytea  NOT NULL UNIQUE
);
CREATE INDEX terms_by_functor ON terms (functor, arity);

CREATE TABLE term_args (
  term bigint NOT NULL,
  pos  bigint NOT NULL,
  arg  bigint NOT NULL,
  PRIMARY KEY (term, pos)
);
CREATE INDEX term_args_by_arg ON term_args (arg, pos, term);

CREATE TABLE term_poses (
  term bigint PRIMARY KEY,
  x double precision NOT NULL, y double precision NOT NULL, z double precision NOT NULL,
  qw double precision NOT NULL, qx double precision NOT NULL, qy double precision NOT NULL,
  qz double precision NOT NULL
);

CREATE TABLE tasks (
  task    bigint NOT NULL,
  episode bigint NOT NULL,
  log_id  bigint NOT NULL,
  parent  bigint,
  name    bigint NOT NULL,
  goal    bigint,
  t_start bigint NOT NULL,
  t_end   bigint,
  outcome bigint,
  result  bigint,
  path    text   NOT NULL DEFAULT '',
  PRIMARY KEY (task, episode),
  UNIQUE (episode, log_id)
) PARTITION BY HASH (episode);
CREATE INDEX tasks_by_parent ON tasks (parent, episode, goal);
CREATE INDEX tasks_top_level ON tasks (episode) WHERE parent IS NULL;
CREATE INDEX tasks_by_goal ON tasks (goal, episode) WHERE goal IS NOT NULL;
CREATE INDEX tasks_by_path ON tasks (path, episode);
CREATE INDEX tasks_by_name ON tasks (name, episode);
CREATE INDEX tasks_by_outcome ON tasks (outcome, goal);

CREATE TABLE task_closure (
  episode    bigint NOT NULL,
  ancestor   bigint NOT NULL,
  descendant bigint NOT NULL,
  depth      bigint NOT NULL,
  PRIMARY KEY (ancestor, descendant, episode)
) PARTITION BY HASH (episode);
CREATE INDEX task_closure_by_descendant ON task_closure (descendant, ancestor);

CREATE TABLE task_status (
  episode bigint NOT NULL,
  task    bigint NOT NULL,
  status  bigint NOT NULL,
  t_begin bigint NOT NULL,
  t_end   bigint NOT NULL,
  PRIMARY KEY (task, t_begin, status, episode)
) PARTITION BY HASH (episode);
CREATE INDEX task_status_by_status ON task_status (status, task);

CREATE TABLE failures (
  failure bigint NOT NULL,
  episode bigint NOT NULL,
  log_id  bigint NOT NULL,
  task    bigint NOT NULL,
  class   bigint NOT NULL,
  t       bigint NOT NULL,
  PRIMARY KEY (failure, episode),
  UNIQUE (episode, log_id)
) PARTITION BY HASH (episode);
CREATE INDEX failures_by_task ON failures (task);
CREATE INDEX failures_by_class ON failures (class, episode);

CREATE TABLE failure_attributes (
  episode bigint NOT NULL,
  failure bigint NOT NULL,
  name    bigint NOT NULL,
  value   bigint NOT NULL,
  PRIMARY KEY (failure, name, episode)
) PARTITION BY HASH (episode);

CREATE TABLE fluents (
  episode bigint NOT NULL,
  fluent  bigint NOT NULL,
  value   bigint NOT NULL,
  t_begin bigint NOT NULL,
  t_end   bigint NOT NULL,
  PRIMARY KEY (episode, fluent, t_begin)
) PARTITION BY HASH (episode);
CREATE INDEX fluents_by_value ON fluents (value, episode);

CREATE TABLE designators (
  designator bigint NOT NULL,
  episode    bigint NOT NULL,
  log_id     bigint NOT NULL,
  type       text   NOT NULL CHECK (type IN ('object', 'location', 'action')),
  t_created  bigint NOT NULL,
  PRIMARY KEY (designator, episode),
  UNIQUE (episode, log_id)
) PARTITION BY HASH (episode);

CREATE TABLE designator_properties (
  episode    bigint NOT NULL,
  designator bigint NOT NULL,
  property   bigint NOT NULL,
  t_begin    bigint NOT NULL,
  t_end      bigint NOT NULL,
  PRIMARY KEY (designator, property, t_begin, episode)
) PARTITION BY HASH (episode);
CREATE INDEX designator_properties_by_property ON designator_properties (property, designator);

CREATE TABLE designator_equates (
  episode    bigint NOT NULL,
  designator bigint NOT NULL,
  previous   bigint NOT NULL,
  t          bigint NOT NULL,
  PRIMARY KEY (designator, previous, episode)
) PARTITION BY HASH (episode);
CREATE INDEX designator_equates_by_previous ON designator_equates (previous);

CREATE TABLE designator_newest (
  episode    bigint NOT NULL,
  designator bigint NOT NULL,
  newest     bigint NOT NULL,
  t_begin    bigint NOT NULL,
  t_end      bigint NOT NULL,
  PRIMARY KEY (designator, t_begin, episode)
) PARTITION BY HASH (episode);
CREATE INDEX designator_newest_by_newest ON designator_newest (newest, t_begin);

CREATE TABLE designator_chain (
  episode    bigint NOT NULL,
  designator bigint NOT NULL,
  member     bigint NOT NULL,
  t_from     bigint NOT NULL,
  PRIMARY KEY (designator, member, episode)
) PARTITION BY HASH (episode);

CREATE TABLE designator_values (
  designator bigint NOT NULL,
  episode    bigint NOT NULL,
  value      bigint NOT NULL,
  t_begin    bigint NOT NULL,
  t_end      bigint NOT NULL,
  PRIMARY KEY (designator, t_begin, episode)
) PARTITION BY HASH (episode);
CREATE INDEX designator_values_by_value ON designator_values (value, episode);

CREATE TABLE occasions (
  episode bigint NOT NULL,
  term    bigint NOT NULL,
  t_begin bigint NOT NULL,
  t_end   bigint NOT NULL,
  PRIMARY KEY (term, episode, t_begin)
) PARTITION BY HASH (episode);
CREATE INDEX occasions_by_episode ON occasions (episode, t_begin);

CREATE TABLE column_values (
  tbl   text   NOT NULL,
  col   text   NOT NULL,
  value bigint NOT NULL,
  rows  bigint NOT NULL,
  share double precision NOT NULL,
  PRIMARY KEY (tbl, col, value)
);

CREATE TABLE term_shapes (
  functor       text   NOT NULL,
  arity         bigint NOT NULL,
  inner_functor text   NOT NULL,
  inner_arity   bigint NOT NULL,
  terms         bigint NOT NULL,
  goal_tasks    bigint NOT NULL,
  occasions     bigint NOT NULL,
  max_duration  bigint NOT NULL,
  PRIMARY KEY (functor, arity, inner_functor, inner_arity)
);

CREATE TABLE events (
  episode bigint NOT NULL,
  term    bigint NOT NULL,
  t       bigint NOT NULL
) PARTITION BY HASH (episode);
CREATE INDEX events_by_term ON events (term, episode, t);
CREATE INDEX events_by_episode ON events (episode, t);

CREATE TABLE poses (
  pose    bigint NOT NULL DEFAULT nextval('poses_seq'),
  episode bigint NOT NULL,
  frame   bigint NOT NULL,
  t       bigint NOT NULL,
  t_end   bigint NOT NULL,
  x double precision NOT NULL, y double precision NOT NULL, z double precision NOT NULL,
  qw double precision NOT NULL, qx double precision NOT NULL, qy double precision NOT NULL,
  qz double precision NOT NULL,
  PRIMARY KEY (pose, episode)
) PARTITION BY HASH (episode);
CREATE INDEX poses_by_frame_time ON poses (episode, frame, t);

CREATE TABLE annotations (
  episode bigint NOT NULL,
  key     text   NOT NULL,
  text    text   NOT NULL,
  t       bigint NOT NULL
) PARTITION BY HASH (episode);
CREATE INDEX annotations_by_episode ON annotations (episode, t);

-- The pose functions compiled queries call (the query engine's SQLite connection registers the same
-- in C++, src/datalog/pose_functions.cpp): a pose value is a pose sample (-poses.pose) or a pose term
-- (term_poses.term); anything else is NULL. PL/pgSQL, not SQL: a SQL function whose body reads a
-- table is planned again on every call (a hundred times slower on a query's thousand rows), and
-- PL/pgSQL reads the pose once where the formula uses it several times.
CREATE FUNCTION cramq_pose(p bigint) RETURNS double precision[] LANGUAGE plpgsql STABLE PARALLEL SAFE AS $$
DECLARE
  r double precision[];
BEGIN
  IF p < 0 THEN
    SELECT ARRAY[x, y, z, qw, qx, qy, qz] INTO r FROM poses WHERE pose = -p LIMIT 1;
  ELSE
    SELECT ARRAY[x, y, z, qw, qx, qy, qz] INTO r FROM term_poses WHERE term = p;
  END IF;
  RETURN r;
END
$$;

CREATE FUNCTION cramq_distance(p bigint, q bigint) RETURNS double precision LANGUAGE plpgsql STABLE PARALLEL SAFE AS $$
DECLARE
  a double precision[] := cramq_pose(p);
  b double precision[] := cramq_pose(q);
BEGIN
  IF a IS NULL OR b IS NULL THEN
    RETURN NULL;
  END IF;
  RETURN sqrt((a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]) + (a[3] - b[3]) * (a[3] - b[3]));
END
$$;

CREATE FUNCTION cramq_position(p bigint, axis integer) RETURNS double precision LANGUAGE sql STABLE PARALLEL SAFE AS $$
  SELECT CASE WHEN axis BETWEEN 0 AND 2 THEN (cramq_pose(p))[axis + 1] END
$$;

-- The heading: the pose's x axis rotated (column 0 of the normalized quaternion's rotation matrix,
-- as Eigen computes it), projected onto the ground plane.
CREATE FUNCTION cramq_yaw(p bigint) RETURNS double precision LANGUAGE plpgsql STABLE PARALLEL SAFE AS $$
DECLARE
  a double precision[] := cramq_pose(p);
  n double precision;
  w double precision;
  x double precision;
  y double precision;
  z double precision;
BEGIN
  IF a IS NULL THEN
    RETURN NULL;
  END IF;
  n := sqrt(a[5] * a[5] + a[6] * a[6] + a[7] * a[7] + a[4] * a[4]);
  IF NOT n > 0 THEN
    n := 1;
  END IF;
  w := a[4] / n;
  x := a[5] / n;
  y := a[6] / n;
  z := a[7] / n;
  RETURN atan2(2 * y * x + 2 * z * w, 1 - (2 * y * y + 2 * z * z));
END
$$;
