WITH RECURSIVE
  r_UnachievedGoalError_1(ep, c0) AS (
    SELECT DISTINCT tk1.episode, tk2.goal FROM tasks AS tk1 CROSS JOIN tasks AS tk2 WHERE tk1.parent IS NULL AND tk1.episode = tk2.episode AND tk2.parent IS NOT NULL AND tk1.task = tk2.parent AND tk2.goal IS NOT NULL AND tk1.t_end IS NOT NULL AND NOT EXISTS (SELECT 1 FROM occasions AS oc7 WHERE oc7.term = COALESCE((SELECT ach10.arg FROM (SELECT DISTINCT tg8.term AS term, ta9.arg AS arg FROM terms AS tg8, term_args AS ta9 WHERE tg8.functor = ?1 AND tg8.arity = 1 AND ta9.term = tg8.term AND ta9.pos = 0) AS ach10 WHERE ach10.term = tk2.goal), tk2.goal) AND tk1.episode = oc7.episode AND oc7.t_begin <= tk1.t_end AND tk1.t_end < oc7.t_end))
SELECT DISTINCT * FROM r_UnachievedGoalError_1;
-- parameters: ?1="Achieve"
