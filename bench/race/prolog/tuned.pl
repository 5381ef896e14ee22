% The race's five questions in SWI-Prolog, written as a Prolog expert would over the facts of
% `cramq export --prolog` (docs/prolog-export.md): goals ordered so that every call has its most
% selective argument bound, tabling for the task closure, and an interval index (a binary search over
% a per-episode array of sample times) for the robot's pose at a time. build_indexes/0 runs once after
% loading; the runner reports it as part of the load time, not the query time.
%
% Answers are sets (as in Datalog): each qN(-Answers) returns a sorted list without duplicates.

:- table subtask_plus/3.
% Subtask+(task, sub), called with the ancestor bound: one table per ancestor, its subtree.
subtask_plus(E, T, S) :- subtask(E, T, S).
subtask_plus(E, T, S) :- subtask(E, T, M), subtask_plus(E, M, S).

% Q1 NavigatedToGrasp(nav, obj): start from the grasp tasks (fewer than tasks), walk their subtrees.
q1(Answers) :-
    findall(E-Nav-Obj,
            ( task_goal(E, Grasp, 'Achieve'('ObjectInHand'(Obj))),
              subtask_plus(E, Grasp, Nav),
              task_goal(E, Nav, 'Achieve'('Loc'('Robot', _)))
            ), L),
    sort(L, Answers).

% DesignatorPropertyAt(d, prop, t): prop in the newest description of d's equate chain as of t.
designator_property_at(E, D, Prop, T) :-
    designator_newest(E, D, N, B, End), B =< T, T < End,
    designator_property(E, N, Prop, PB, PE), PB =< T, T < PE.

% Q2 GraspedGreen(obj)
q2(Answers) :-
    findall(E-Obj,
            ( task_outcome(E, T, 'Done'),
              task_goal(E, T, 'Achieve'('ObjectInHand'(Obj))),
              task_end(E, T, Te),
              designator_value(E, D, Obj, B, End), B =< Te, Te < End,
              designator_property_at(E, D, 'Color'('Green'), Te)
            ), L),
    sort(L, Answers).

% Holds(o, t) on logged occasions; Holds(Achieve(s), t) is Holds(s, t) (design.md).
holds_at(E, O, T) :- occasion(E, O, B, End), B =< T, T < End, !.
holds_at(E, 'Achieve'(S), T) :- occasion(E, S, B, End), B =< T, T < End, !.

% Q3 UnachievedGoalError(o)
q3(Answers) :-
    findall(E-O,
            ( top_level(E, TT), task_end(E, TT, T),
              subtask(E, TT, Task), task_goal(E, Task, O),
              \+ holds_at(E, O, T)
            ), L),
    sort(L, Answers).

% Q4 RobotAt(t, p): the robot's pose sample in force at each query_time(E, T). The index is a pair of
% arrays per episode (sample times, sample values) kept in global variables: nb_getval/2 hands out the
% stored term without copying it, where a fact holding the arrays would be copied on every call.
build_indexes :-
    forall(episode(E, _, _, _),
           ( findall(T-p(X, Y, Z, Qw, Qx, Qy, Qz), pose(E, 'Robot', T, X, Y, Z, Qw, Qx, Qy, Qz), Ps),
             pairs_keys_values(Ps, Ts, Vs),
             Times =.. [t|Ts], Values =.. [v|Vs],
             pose_key(E, Key), nb_setval(Key, Times-Values) )).
pose_key(E, Key) :- atom_concat(cramq_robot_poses_, E, Key).

% The largest I with arg(I, Times) =< T, by bisection; fails when T precedes the first sample.
last_at_or_before(Times, T, I) :-
    functor(Times, _, N), N > 0, arg(1, Times, T1), T1 =< T,
    bisect(Times, T, 1, N, I).
bisect(_, _, Lo, Lo, Lo) :- !.
bisect(Times, T, Lo, Hi, I) :-
    Mid is (Lo + Hi + 1) // 2, arg(Mid, Times, TM),
    (   TM =< T -> bisect(Times, T, Mid, Hi, I) ; Hi1 is Mid - 1, bisect(Times, T, Lo, Hi1, I) ).

% Holds(Loc(Robot, p), t) also holds for the belief occasions Loc(Robot, place) (design.md); occasion/4
% is indexed on its first two arguments by SWI's JIT indexing, and an episode has a few of them.
q4(Answers) :-
    findall(E-T-P,
            ( query_time(E, T),
              (   pose_key(E, Key), nb_getval(Key, Times-Values),
                  last_at_or_before(Times, T, I), arg(I, Values, P)
              ;   occasion(E, 'Loc'('Robot', P), B, End), B =< T, T < End
              )
            ), L),
    sort(L, Answers).

% Q5 goals that failed in one episode and succeeded in another: (episode it failed in, goal).
% Grouping by goal with one sort beats probing task_goal/3 by its (compound) third argument.
q5(Answers) :-
    findall(G-E, (task_outcome(E, T, 'Done'), task_goal(E, T, G)), Done0),
    sort(Done0, Done), group_pairs_by_key(Done, DoneByGoal), list_to_assoc(DoneByGoal, DoneAssoc),
    findall(E-G, (task_outcome(E, T, 'Failed'), task_goal(E, T, G)), Failed0),
    sort(Failed0, Failed),
    include(succeeded_elsewhere(DoneAssoc), Failed, Answers).
succeeded_elsewhere(DoneAssoc, E-G) :-
    get_assoc(G, DoneAssoc, Es), member(E2, Es), E2 \== E, !.
