WITH RECURSIVE
  r_RobotAtFailure_3(ep, c0, c1, c2) AS (
    SELECT DISTINCT f1.episode, f1.task, f1.class, a6.arg FROM failures AS f1 CROSS JOIN tasks AS tk2 CROSS JOIN terms AS t4 CROSS JOIN term_args AS a5 CROSS JOIN term_args AS a6 CROSS JOIN occasions AS oc3 WHERE f1.task = tk2.task AND tk2.t_end IS NOT NULL AND f1.episode = tk2.episode AND t4.term = oc3.term AND t4.functor = ?1 AND t4.arity = 2 AND t4.kind = 5 AND a5.term = t4.term AND a5.pos = 0 AND a5.arg = ?2 AND a6.term = t4.term AND a6.pos = 1 AND f1.episode = oc3.episode AND oc3.t_begin <= tk2.t_end AND tk2.t_end < oc3.t_end
    UNION SELECT DISTINCT f7.episode, f7.task, f7.class, (-ps9.pose) FROM failures AS f7 CROSS JOIN tasks AS tk8 CROSS JOIN poses AS ps9 WHERE f7.task = tk8.task AND tk8.t_end IS NOT NULL AND f7.episode = tk8.episode AND ps9.pose = (SELECT pose FROM poses WHERE episode = f7.episode AND frame = ?2 AND t <= tk8.t_end ORDER BY t DESC LIMIT 1) AND tk8.t_end < ps9.t_end),
  r_q_Query_3(ep, c0, c1, c2) AS (
    SELECT DISTINCT u10.ep, u10.c0, u10.c1, u10.c2 FROM r_RobotAtFailure_3 AS u10)
SELECT DISTINCT * FROM r_q_Query_3;
-- parameters: ?1="Loc" ?2=5
