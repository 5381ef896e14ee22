WITH RECURSIVE
  r_UnachievedGoalError_1(ep, c0) AS (
    SELECT DISTINCT tk1.episode, tk2.goal FROM tasks AS tk1 CROSS JOIN tasks AS tk2 WHERE tk1.parent IS NULL AND tk1.t_end IS NOT NULL AND tk2.parent IS NOT NULL AND tk1.task = tk2.parent AND tk1.episode = tk2.episode AND tk2.goal IS NOT NULL AND NOT EXISTS (SELECT 1 FROM occasions AS oc3 WHERE oc3.term = COALESCE((SELECT ta5.arg FROM terms AS tg4, term_args AS ta5 WHERE tg4.term = tk2.goal AND tg4.functor = ?1 AND tg4.arity = 1 AND ta5.term = tg4.term AND ta5.pos = 0), tk2.goal) AND tk1.episode = oc3.episode AND oc3.t_begin <= tk1.t_end AND tk1.t_end < oc3.t_end))
SELECT DISTINCT * FROM r_UnachievedGoalError_1;
-- parameters: ?1="Achieve"
