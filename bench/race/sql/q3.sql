-- Q3 UnachievedGoalError(o): goals of direct subtasks of a top-level task that do not hold when the
-- top-level task ends; Holds(Achieve(s), t) is Holds(s, t). Each NOT EXISTS is a seek on the occasions
-- primary key (term, episode, t_begin).
SELECT DISTINCT tt.episode, g.text
FROM tasks tt
JOIN tasks task ON task.parent = tt.task
JOIN terms g ON g.term = task.goal
WHERE tt.parent IS NULL AND tt.t_end IS NOT NULL
  AND NOT EXISTS (SELECT 1 FROM occasions o
                  WHERE o.term = task.goal AND o.episode = tt.episode
                    AND o.t_begin <= tt.t_end AND tt.t_end < o.t_end)
  AND NOT (g.functor = 'Achieve' AND g.arity = 1 AND EXISTS (
         SELECT 1 FROM term_args a
         JOIN occasions o ON o.term = a.arg AND o.episode = tt.episode
                         AND o.t_begin <= tt.t_end AND tt.t_end < o.t_end
         WHERE a.term = task.goal AND a.pos = 0));
