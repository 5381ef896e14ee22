-- Q1 NavigatedToGrasp(nav, obj), tuned for the deep corpus (objects of their own in every episode:
-- thousands of ObjectInHand goals, where set-table has six). The navigation goals Achieve(Loc(Robot, _))
-- are few (one per place) and materialized once; from each navigation task, one seek per ancestor in
-- the closure, and the ancestor's goal decomposed by seeks (Achieve, then ObjectInHand, then its
-- argument) instead of listing every grasp goal of the corpus. CROSS JOIN fixes that order.
WITH
robot AS (SELECT term FROM terms WHERE kind = 1 AND functor = 'Robot'),
nav_goal AS MATERIALIZED (   -- Achieve(Loc(Robot, _))
  SELECT a.term AS goal
  FROM terms l
  JOIN term_args l0 ON l0.term = l.term AND l0.pos = 0 AND l0.arg = (SELECT term FROM robot)
  JOIN term_args a0 ON a0.arg = l.term AND a0.pos = 0
  JOIN terms a ON a.term = a0.term AND a.functor = 'Achieve' AND a.arity = 1
  WHERE l.functor = 'Loc' AND l.arity = 2)
SELECT DISTINCT nav.episode, nav.task, o.text
FROM nav_goal ng
CROSS JOIN tasks nav ON nav.goal = ng.goal
CROSS JOIN task_closure c ON c.descendant = nav.task
CROSS JOIN tasks grasp ON grasp.task = c.ancestor
CROSS JOIN terms a ON a.term = grasp.goal AND a.functor = 'Achieve' AND a.arity = 1
CROSS JOIN term_args a0 ON a0.term = a.term AND a0.pos = 0
CROSS JOIN terms h ON h.term = a0.arg AND h.functor = 'ObjectInHand' AND h.arity = 1
CROSS JOIN term_args h0 ON h0.term = h.term AND h0.pos = 0
JOIN terms o ON o.term = h0.arg;
