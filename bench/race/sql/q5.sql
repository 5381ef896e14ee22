-- Q5 goals that failed in one episode and succeeded in another: (the episode it failed in, goal).
-- One pass over the failed tasks; the EXISTS seeks tasks_by_goal and stops at the first success in
-- another episode.
WITH done AS (SELECT term FROM terms WHERE kind = 1 AND functor = 'Done'),
failed AS (SELECT term FROM terms WHERE kind = 1 AND functor = 'Failed')
SELECT DISTINCT f.episode, g.text
FROM tasks f
JOIN terms g ON g.term = f.goal
WHERE f.outcome = (SELECT term FROM failed) AND f.goal IS NOT NULL
  AND EXISTS (SELECT 1 FROM tasks s
              WHERE s.goal = f.goal AND s.outcome = (SELECT term FROM done) AND s.episode <> f.episode);
