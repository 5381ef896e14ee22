WITH RECURSIVE
  r_GraspedGreen_1(ep, c0) AS (
    SELECT DISTINCT tk1.episode, a5.arg FROM tasks AS tk1, terms AS t2, term_args AS a3, terms AS t4, term_args AS a5 WHERE t2.functor = ?1 AND t2.arity = 1 AND t2.kind = 5 AND a3.term = t2.term AND a3.pos = 0 AND t4.functor = ?2 AND t4.arity = 1 AND t4.kind = 5 AND a5.term = t4.term AND a5.pos = 0 AND t4.term = a3.arg AND t2.term = tk1.goal AND tk1.outcome = ?3 AND EXISTS (SELECT 1 FROM designator_values AS dv6 CROSS JOIN designator_newest AS dn7 CROSS JOIN designator_properties AS dp8 WHERE tk1.t_end IS NOT NULL AND a5.arg = dv6.value AND dv6.t_begin <= tk1.t_end AND tk1.t_end < dv6.t_end AND tk1.episode = dv6.episode AND dn7.designator = dv6.designator AND dn7.t_begin <= tk1.t_end AND tk1.t_end < dn7.t_end AND dp8.designator = dn7.newest AND dp8.property = ?4 AND dp8.t_begin <= tk1.t_end AND tk1.t_end < dp8.t_end)),
  r_q_Query_1(ep, c0) AS (
    SELECT u10.ep, u10.c0 FROM r_GraspedGreen_1 AS u10)
SELECT * FROM r_q_Query_1;
-- parameters: ?1="Achieve" ?2="ObjectInHand" ?3=13 ?4=31
