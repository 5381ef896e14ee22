-- Q4 RobotAt(t, p) :- QueryTime(t), Holds(Loc(Robot, p), t): for each (episode, t) in the temp table
-- query_times, the Robot pose sample in force at t. max(t) over the index range (episode, frame, t <= ?)
-- is one seek to the range's end on poses_by_frame_time; a second seek fetches that sample's row, which
-- must not have ended before t.
WITH robot AS (SELECT term FROM terms WHERE kind = 1 AND functor = 'Robot'),
hit AS (
  SELECT q.episode, q.t,
         (SELECT max(p.t) FROM poses p
          WHERE p.episode = q.episode AND p.frame = (SELECT term FROM robot) AND p.t <= q.t) AS t0
  FROM query_times q)
SELECT DISTINCT h.episode, h.t, p.x, p.y, p.z, p.qw, p.qx, p.qy, p.qz
FROM hit h
CROSS JOIN poses p INDEXED BY poses_by_frame_time  -- CROSS JOIN: query times outside, poses inside
  ON p.episode = h.episode AND p.frame = (SELECT term FROM robot) AND p.t = h.t0
WHERE h.t < p.t_end;
