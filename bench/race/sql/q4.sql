-- Q4 RobotAt(t, p) :- QueryTime(t), Holds(Loc(Robot, p), t): for each (episode, t) in the temp table
-- query_times, the Robot pose sample in force at t. One descending seek on poses_by_frame_time
-- (episode, frame, t) per query time, then a check that the sample has not ended.
WITH robot AS (SELECT term FROM terms WHERE kind = 1 AND functor = 'Robot'),
hit AS (
  SELECT q.episode, q.t,
         (SELECT p.pose FROM poses p
          WHERE p.episode = q.episode AND p.frame = (SELECT term FROM robot) AND p.t <= q.t
          ORDER BY p.t DESC LIMIT 1) AS pose
  FROM query_times q)
SELECT DISTINCT h.episode, h.t, p.x, p.y, p.z, p.qw, p.qx, p.qy, p.qz
FROM hit h JOIN poses p ON p.pose = h.pose
WHERE h.t < p.t_end;
