WITH RECURSIVE
  r_Fails_2(ep, c0, c1) AS (
    SELECT ep, h0, COUNT(DISTINCT h1) FROM (SELECT DISTINCT f1.episode AS ep, f1.class AS h0, f1.task AS h1, f1.episode AS x0, f1.class AS x1, f1.failure AS x2, f1.task AS x3 FROM failures AS f1) GROUP BY ep, h0),
  r_q_Query_2(ep, c0, c1) AS (
    SELECT u2.ep, u2.c0, u2.c1 FROM r_Fails_2 AS u2)
SELECT * FROM r_q_Query_2;
