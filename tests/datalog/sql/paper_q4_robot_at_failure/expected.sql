WITH RECURSIVE
  r_RobotAtFailure_3(ep, c0, c1, c2) AS (
    SELECT DISTINCT f1.episode, f1.task, f1.class, p7.v0 FROM failures AS f1 CROSS JOIN tasks AS tk2 CROSS JOIN (SELECT DISTINCT t4.term AS term, a6.arg AS v0 FROM terms AS t4, term_args AS a5, term_args AS a6 WHERE t4.functor = ?1 AND t4.arity = 2 AND t4.kind = 5 AND a5.term = t4.term AND a5.pos = 0 AND a5.arg = ?2 AND a6.term = t4.term AND a6.pos = 1) AS p7 CROSS JOIN occasions AS oc3 WHERE f1.task = tk2.task AND tk2.t_end IS NOT NULL AND p7.term = oc3.term AND f1.episode = oc3.episode AND oc3.t_begin <= tk2.t_end AND tk2.t_end < oc3.t_end
    UNION SELECT DISTINCT f8.episode, f8.task, f8.class, (-ps10.pose) FROM failures AS f8 CROSS JOIN tasks AS tk9 CROSS JOIN poses AS ps10 WHERE f8.task = tk9.task AND tk9.t_end IS NOT NULL AND ps10.pose = (SELECT pose FROM poses WHERE episode = f8.episode AND frame = ?2 AND t <= tk9.t_end ORDER BY t DESC LIMIT 1) AND tk9.t_end < ps10.t_end),
  r_q_Query_3(ep, c0, c1, c2) AS (
    SELECT u11.ep, u11.c0, u11.c1, u11.c2 FROM r_RobotAtFailure_3 AS u11)
SELECT * FROM r_q_Query_3;
-- parameters: ?1="Loc" ?2=5
