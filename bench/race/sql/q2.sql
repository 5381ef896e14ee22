-- Q2 GraspedGreen(obj): grasp tasks that ended Done, whose object a designator resolved to at the
-- task's end, with Color(Green) in the newest description of that designator's chain at that time.
WITH
done AS (SELECT term FROM terms WHERE kind = 1 AND functor = 'Done'),
green AS (   -- the term Color(Green)
  SELECT c.term FROM terms c
  JOIN term_args c0 ON c0.term = c.term AND c0.pos = 0
  JOIN terms g ON g.term = c0.arg AND g.kind = 1 AND g.functor = 'Green'
  WHERE c.functor = 'Color' AND c.arity = 1),
grasp_goal AS MATERIALIZED (
  SELECT a.term AS goal, h0.arg AS obj
  FROM terms h
  JOIN term_args h0 ON h0.term = h.term AND h0.pos = 0
  JOIN term_args a0 ON a0.arg = h.term AND a0.pos = 0
  JOIN terms a ON a.term = a0.term AND a.functor = 'Achieve' AND a.arity = 1
  WHERE h.functor = 'ObjectInHand' AND h.arity = 1)
SELECT DISTINCT t.episode, o.text
FROM grasp_goal gg   -- a few goal terms, MATERIALIZED once; CROSS JOIN keeps them first
CROSS JOIN tasks t ON t.goal = gg.goal
-- The object's designators in the task's episode: one seek on designator_values_by_value (value, episode).
CROSS JOIN designator_values v ON v.value = gg.obj AND v.episode = t.episode
                              AND v.t_begin <= t.t_end AND t.t_end < v.t_end
JOIN designator_newest n ON n.designator = v.designator AND n.t_begin <= t.t_end AND t.t_end < n.t_end
JOIN designator_properties p ON p.designator = n.newest AND p.property IN (SELECT term FROM green)
                            AND p.t_begin <= t.t_end AND t.t_end < p.t_end
JOIN terms o ON o.term = gg.obj
WHERE t.outcome = (SELECT term FROM done) AND t.t_end IS NOT NULL;
