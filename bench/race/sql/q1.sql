-- Q1 NavigatedToGrasp(nav, obj): navigation tasks below a grasp task, and the object grasped.
-- Hand-written: resolve the goal shapes to term ids once (few rows), then one seek per task into the
-- closure table by descendant.
WITH
robot AS (SELECT term FROM terms WHERE kind = 1 AND functor = 'Robot'),
nav_goal AS (   -- Achieve(Loc(Robot, _))
  SELECT a.term AS goal
  FROM terms l
  JOIN term_args l0 ON l0.term = l.term AND l0.pos = 0 AND l0.arg = (SELECT term FROM robot)
  JOIN term_args a0 ON a0.arg = l.term AND a0.pos = 0
  JOIN terms a ON a.term = a0.term AND a.functor = 'Achieve' AND a.arity = 1
  WHERE l.functor = 'Loc' AND l.arity = 2),
grasp_goal AS (   -- Achieve(ObjectInHand(obj))
  SELECT a.term AS goal, h0.arg AS obj
  FROM terms h
  JOIN term_args h0 ON h0.term = h.term AND h0.pos = 0
  JOIN term_args a0 ON a0.arg = h.term AND a0.pos = 0
  JOIN terms a ON a.term = a0.term AND a.functor = 'Achieve' AND a.arity = 1
  WHERE h.functor = 'ObjectInHand' AND h.arity = 1)
SELECT DISTINCT nav.episode, nav.task, o.text
FROM nav_goal ng
JOIN tasks nav ON nav.goal = ng.goal
JOIN task_closure c ON c.descendant = nav.task
JOIN tasks grasp ON grasp.task = c.ancestor
JOIN grasp_goal gg ON gg.goal = grasp.goal
JOIN terms o ON o.term = gg.obj;
