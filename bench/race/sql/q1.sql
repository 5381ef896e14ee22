-- Q1 NavigatedToGrasp(nav, obj): navigation tasks below a grasp task, and the object grasped.
-- Hand-written: resolve the goal shapes to term ids once (MATERIALIZED: a few rows), then the navigation
-- tasks by goal, then one seek per task into the closure table by descendant (CROSS JOIN fixes that
-- order: SQLite's estimates of the goal shapes are far too high, and it scanned every task instead).
WITH
robot AS (SELECT term FROM terms WHERE kind = 1 AND functor = 'Robot'),
nav_goal AS MATERIALIZED (   -- Achieve(Loc(Robot, _))
  SELECT a.term AS goal
  FROM terms l
  JOIN term_args l0 ON l0.term = l.term AND l0.pos = 0 AND l0.arg = (SELECT term FROM robot)
  JOIN term_args a0 ON a0.arg = l.term AND a0.pos = 0
  JOIN terms a ON a.term = a0.term AND a.functor = 'Achieve' AND a.arity = 1
  WHERE l.functor = 'Loc' AND l.arity = 2),
grasp_goal AS MATERIALIZED (   -- Achieve(ObjectInHand(obj))
  SELECT a.term AS goal, h0.arg AS obj
  FROM terms h
  JOIN term_args h0 ON h0.term = h.term AND h0.pos = 0
  JOIN term_args a0 ON a0.arg = h.term AND a0.pos = 0
  JOIN terms a ON a.term = a0.term AND a.functor = 'Achieve' AND a.arity = 1
  WHERE h.functor = 'ObjectInHand' AND h.arity = 1)
SELECT DISTINCT nav.episode, nav.task, o.text
FROM nav_goal ng
CROSS JOIN tasks nav ON nav.goal = ng.goal
CROSS JOIN task_closure c ON c.descendant = nav.task
CROSS JOIN tasks grasp ON grasp.task = c.ancestor
CROSS JOIN grasp_goal gg ON gg.goal = grasp.goal
JOIN terms o ON o.term = gg.obj;
