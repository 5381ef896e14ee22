WITH RECURSIVE
  r_GraspedGreen_1(ep, c0) AS (
    SELECT DISTINCT tk1.episode, a5.arg FROM tasks AS tk1, terms AS t2, term_args AS a3, terms AS t4, term_args AS a5 WHERE t2.term = tk1.goal AND t2.functor = ?1 AND t2.arity = 1 AND t2.kind = 5 AND a3.term = t2.term AND a3.pos = 0 AND t4.term = a3.arg AND t4.functor = ?2 AND t4.arity = 1 AND t4.kind = 5 AND a5.term = t4.term AND a5.pos = 0 AND tk1.outcome = ?3 AND EXISTS (SELECT 1 FROM designators AS dg7 CROSS JOIN designator_values AS dv6 CROSS JOIN designator_newest AS dn8 CROSS JOIN designator_properties AS dp9 CROSS JOIN designators AS dg10 WHERE tk1.t_end IS NOT NULL AND a5.arg = +dv6.value AND dv6.t_begin <= tk1.t_end AND tk1.t_end < dv6.t_end AND dg7.designator = dv6.designator AND tk1.episode = dg7.episode AND dn8.designator IN (SELECT dv6.designator UNION ALL SELECT dv11.designator FROM designator_values AS dv11 WHERE dv11.value = dv6.designator AND dv11.t_begin <= tk1.t_end AND tk1.t_end < dv11.t_end) AND dn8.t_begin <= tk1.t_end AND tk1.t_end < dn8.t_end AND dp9.designator = dn8.newest AND dp9.property = ?4 AND dp9.t_begin <= tk1.t_end AND tk1.t_end < dp9.t_end AND dg10.designator = dn8.designator AND tk1.episode = dg10.episode)),
  r_q_Query_1(ep, c0) AS (
    SELECT DISTINCT u12.ep, u12.c0 FROM r_GraspedGreen_1 AS u12)
SELECT DISTINCT * FROM r_q_Query_1;
-- parameters: ?1="Achieve" ?2="ObjectInHand" ?3=13 ?4=31
