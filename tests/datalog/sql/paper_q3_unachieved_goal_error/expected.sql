WITH RECURSIVE
  r_UnachievedGoalError_1(ep, c0) AS (
    SELECT DISTINCT tk1.episode, tk2.goal FROM tasks AS tk1 CROSS JOIN tasks AS tk2 WHERE tk1.parent IS NULL AND tk1.episode = tk2.episode AND tk2.parent IS NOT NULL AND tk1.task = tk2.parent AND tk2.goal IS NOT NULL AND tk1.t_end IS NOT NULL AND NOT EXISTS (SELECT 1 FROM occasions AS oc6 WHERE oc6.term = COALESCE((SELECT ta8.arg FROM terms AS tg7, term_args AS ta8 WHERE tg7.term = tk2.goal AND tg7.functor = ?1 AND tg7.arity = 1 AND ta8.term = tg7.term AND ta8.pos = 0), tk2.goal) AND tk1.episode = oc6.episode AND oc6.t_begin <= tk1.t_end AND tk1.t_end < oc6.t_end))
SELECT DISTINCT * FROM r_UnachievedGoalError_1;
-- parameters: ?1="Achieve"
