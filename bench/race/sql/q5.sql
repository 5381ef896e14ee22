-- Q5 goals that failed in one episode and succeeded in another: (the episode it failed in, goal).
-- One pass over the failed tasks; the EXISTS seeks tasks_by_goal and stops at the first success in
-- another episode. INDEXED BY: SQLite's statistics say a third of the tasks per outcome (the mean),
-- and without it the planner scans every task with a goal instead of the few failed ones.
WITH done AS (SELECT term FROM terms WHERE kind = 1 AND functor = 'Done'),
failed AS (SELECT term FROM terms WHERE kind = 1 AND functor = 'Failed')
SELECT DISTINCT f.episode, g.text
FROM tasks f INDEXED BY tasks_by_outcome
JOIN terms g ON g.term = f.goal
WHERE f.outcome = (SELECT term FROM failed) AND f.goal IS NOT NULL
  AND EXISTS (SELECT 1 FROM tasks s
              WHERE s.goal = f.goal AND s.outcome = (SELECT term FROM done) AND s.episode <> f.episode);
