CREATE TEMP TABLE temp.cramq_r_Succ_2 (ep, c0, c1);
WITH RECURSIVE r_Succ_2(ep, c0, c1) AS (
    SELECT * FROM (VALUES (0, ?1, ?2), (0, ?2, ?3), (0, ?3, ?4)) AS f)
INSERT INTO temp.cramq_r_Succ_2 SELECT * FROM r_Succ_2;
CREATE TEMP TABLE temp.cramq_r_Even_1 (ep, c0);
CREATE TEMP TABLE temp.cramq_d_Even_1 (ep, c0);
CREATE TEMP TABLE temp.cramq_n_Even_1 (ep, c0);
CREATE TEMP TABLE temp.cramq_r_Odd_1 (ep, c0);
CREATE TEMP TABLE temp.cramq_d_Odd_1 (ep, c0);
CREATE TEMP TABLE temp.cramq_n_Odd_1 (ep, c0);
INSERT INTO temp.cramq_r_Even_1 SELECT 0, ?1;
INSERT INTO temp.cramq_d_Even_1 SELECT * FROM temp.cramq_r_Even_1;
INSERT INTO temp.cramq_d_Odd_1 SELECT * FROM temp.cramq_r_Odd_1;
-- repeat until no new rows:
  DELETE FROM temp.cramq_n_Even_1;
  DELETE FROM temp.cramq_n_Odd_1;
  INSERT INTO temp.cramq_n_Even_1 SELECT 0, u1.c1 FROM temp.cramq_r_Succ_2 AS u1 CROSS JOIN temp.cramq_d_Odd_1 AS u2 WHERE u1.c0 = u2.c0 EXCEPT SELECT * FROM temp.cramq_r_Even_1;
  INSERT INTO temp.cramq_n_Odd_1 SELECT 0, u3.c1 FROM temp.cramq_r_Succ_2 AS u3 CROSS JOIN temp.cramq_d_Even_1 AS u4 WHERE u3.c0 = u4.c0 EXCEPT SELECT * FROM temp.cramq_r_Odd_1;
  DELETE FROM temp.cramq_d_Even_1;
  INSERT INTO temp.cramq_d_Even_1 SELECT DISTINCT * FROM temp.cramq_n_Even_1;
  INSERT INTO temp.cramq_r_Even_1 SELECT * FROM temp.cramq_d_Even_1;
  DELETE FROM temp.cramq_d_Odd_1;
  INSERT INTO temp.cramq_d_Odd_1 SELECT DISTINCT * FROM temp.cramq_n_Odd_1;
  INSERT INTO temp.cramq_r_Odd_1 SELECT * FROM temp.cramq_d_Odd_1;
-- end repeat
CREATE TEMP TABLE temp.cramq_r_q_Query_1 (ep, c0);
WITH RECURSIVE r_q_Query_1(ep, c0) AS (
    SELECT 0, u5.c0 FROM temp.cramq_r_Odd_1 AS u5)
INSERT INTO temp.cramq_r_q_Query_1 SELECT * FROM r_q_Query_1;
SELECT * FROM temp.cramq_r_q_Query_1;
-- parameters: ?1=1152921504606846976 ?2=1152921504606846977 ?3=1152921504606846978 ?4=1152921504606846979
