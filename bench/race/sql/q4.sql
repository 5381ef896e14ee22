-- Q4 RobotAt(t, p) :- QueryTime(t), Holds(Loc(Robot, p), t): for each (episode, t) in the temp table
-- query_times, every p that holds there. As design.md defines Holds, that is the Robot pose sample in
-- force at t, and also the belief occasions Loc(Robot, place) that hold at t (the robot is at the
-- Counter while it works there).
-- Poses: the latest Robot sample at or before t, one seek of the poses table (ORDER BY t DESC LIMIT 1
-- on one episode and frame), which must not have ended before t.
-- Occasions: the Loc(Robot, _) terms first (a handful), then one primary-key range per (term, episode).
WITH robot AS (SELECT term FROM terms WHERE kind = 1 AND functor = 'Robot'),
robot_loc AS (   -- Loc(Robot, place) terms, with the place
  SELECT l.term, l1.arg AS place
  FROM terms l
  JOIN term_args l0 ON l0.term = l.term AND l0.pos = 0 AND l0.arg = (SELECT term FROM robot)
  JOIN term_args l1 ON l1.term = l.term AND l1.pos = 1
  WHERE l.functor = 'Loc' AND l.arity = 2 AND l.kind = 5)
SELECT DISTINCT q.episode, q.t, 'pose', p.x, p.y, p.z, p.qw, p.qx, p.qy, p.qz
FROM query_times q
CROSS JOIN poses p  -- CROSS JOIN: query times outside, poses inside
  ON p.pose = (SELECT s.pose FROM poses s WHERE s.episode = q.episode AND s.frame = (SELECT term FROM robot)
               AND s.t <= q.t ORDER BY s.t DESC LIMIT 1)
WHERE q.t < p.t_end
UNION
SELECT DISTINCT q.episode, q.t, pl.text, NULL, NULL, NULL, NULL, NULL, NULL, NULL
FROM query_times q
CROSS JOIN robot_loc rl
CROSS JOIN occasions o ON o.term = rl.term AND o.episode = q.episode AND o.t_begin <= q.t AND q.t < o.t_end
JOIN terms pl ON pl.term = rl.place;
