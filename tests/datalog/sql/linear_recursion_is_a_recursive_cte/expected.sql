WITH RECURSIVE
  r_Edge_2(ep, c0, c1) AS (
    SELECT * FROM (VALUES (0, ?1, ?2), (0, ?2, ?3), (0, ?3, ?1)) AS f),
  r_Reach_2(ep, c0, c1) AS (
    SELECT 0, u1.c0, u1.c1 FROM r_Edge_2 AS u1
    UNION SELECT 0, u3.c0, u2.c1 FROM r_Edge_2 AS u2 CROSS JOIN r_Reach_2 AS u3 WHERE u2.c0 = u3.c1),
  r_q_Query_1(ep, c0) AS (
    SELECT DISTINCT 0, u4.c1 FROM r_Reach_2 AS u4 WHERE u4.c0 = ?1)
SELECT * FROM r_q_Query_1;
-- parameters: ?1=1152921504606846976 ?2=1152921504606846977 ?3=1152921504606846978
