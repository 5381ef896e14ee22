% The race's five questions written as a user of the paper's system would: the formulas transcribed
% literally (goal order of the paper, the closure as plain recursion, Holds as "the last sample before
% t"), no tabling, no cuts, no auxiliary indexes. The runner bounds each query with a timeout.

subtask_plus(E, T, S) :- subtask(E, T, S).
subtask_plus(E, T, S) :- subtask(E, T, M), subtask_plus(E, M, S).

q1(Answers) :-
    findall(E-Nav-Obj,
            ( task_goal(E, Nav, 'Achieve'('Loc'('Robot', _))),
              subtask_plus(E, Grasp, Nav),
              task_goal(E, Grasp, 'Achieve'('ObjectInHand'(Obj)))
            ), L),
    sort(L, Answers).

designator_property_at(E, D, Prop, T) :-
    designator_newest(E, D, N, B, End), B =< T, T < End,
    designator_property(E, N, Prop, PB, PE), PB =< T, T < PE.

q2(Answers) :-
    findall(E-Obj,
            ( task(E, T),
              task_goal(E, T, 'Achieve'('ObjectInHand'(Obj))),
              task_outcome(E, T, 'Done'),
              task_end(E, T, Te),
              designator_value(E, D, Obj, B, End), B =< Te, Te < End,
              designator_property_at(E, D, 'Color'('Green'), Te)
            ), L),
    sort(L, Answers).

holds(E, O, T) :- occasion(E, O, B, End), B =< T, T < End.
holds(E, 'Achieve'(S), T) :- occasion(E, S, B, End), B =< T, T < End.

q3(Answers) :-
    findall(E-O,
            ( top_level(E, TT), task(E, Task), subtask(E, TT, Task),
              task_goal(E, Task, O), task_end(E, TT, T),
              \+ holds(E, O, T)
            ), L),
    sort(L, Answers).

% Holds(Loc(Robot, p), t): the sample at or before t with no later sample at or before t.
robot_at(E, T, p(X, Y, Z, Qw, Qx, Qy, Qz)) :-
    pose(E, 'Robot', T0, X, Y, Z, Qw, Qx, Qy, Qz), T0 =< T,
    \+ ( pose(E, 'Robot', T1, _, _, _, _, _, _, _), T1 > T0, T1 =< T ).
robot_at(E, T, P) :- occasion(E, 'Loc'('Robot', P), B, End), B =< T, T < End.

q4(Answers) :-
    findall(E-T-P, (query_time(E, T), robot_at(E, T, P)), L),
    sort(L, Answers).

q5(Answers) :-
    findall(E1-G,
            ( task_goal(E1, T1, G), task_outcome(E1, T1, 'Failed'),
              task_goal(E2, T2, G), task_outcome(E2, T2, 'Done'), E1 \== E2
            ), L),
    sort(L, Answers).

build_indexes.
