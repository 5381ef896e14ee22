WITH RECURSIVE
  r_NavigatedToGrasp_2(ep, c0, c1) AS (
    SELECT DISTINCT tk1.episode, tk1.task, p13.v0 FROM terms AS t2, term_args AS a3, terms AS t4, term_args AS a5, term_args AS a6, tasks AS tk1 CROSS JOIN task_closure AS tc7 CROSS JOIN tasks AS tk8 CROSS JOIN (SELECT DISTINCT t9.term AS term, a12.arg AS v0 FROM terms AS t9, term_args AS a10, terms AS t11, term_args AS a12 WHERE t9.functor = ?1 AND t9.arity = 1 AND t9.kind = 5 AND a10.term = t9.term AND a10.pos = 0 AND t11.functor = ?4 AND t11.arity = 1 AND t11.kind = 5 AND a12.term = t11.term AND a12.pos = 0 AND t11.term = a10.arg) AS p13 WHERE t2.functor = ?1 AND t2.arity = 1 AND t2.kind = 5 AND a3.term = t2.term AND a3.pos = 0 AND t4.functor = ?2 AND t4.arity = 2 AND t4.kind = 5 AND a5.term = t4.term AND a5.pos = 0 AND a5.arg = ?3 AND a6.term = t4.term AND a6.pos = 1 AND t4.term = a3.arg AND t2.term = tk1.goal AND tk1.task = tc7.descendant AND tc7.ancestor = tk8.task AND p13.term = tk8.goal),
  r_q_Query_2(ep, c0, c1) AS (
    SELECT u14.ep, u14.c0, u14.c1 FROM r_NavigatedToGrasp_2 AS u14)
SELECT * FROM r_q_Query_2;
-- parameters: ?1="Achieve" ?2="Loc" ?3=5 ?4="ObjectInHand"
