% Race runner: swipl run.pl -- VARIANT FACTS QUERY_TIMES RUNS TIMEOUT_S
%   VARIANT      tuned | naive (loads VARIANT.pl from this directory)
%   FACTS        the output of `cramq export --prolog` (a .pl, or the .qlf that qcompile made of it)
%   QUERY_TIMES  query_time(E, T) facts for Q4
% Prints `load <seconds>` (consulting the facts plus build_indexes/0), then one line per query:
%   `Qn <median ms> <answers> <runs>` or `Qn timeout <timeout s> - 0`.
% Tables are abolished before every run, so that each run computes the closure afresh.
:- use_module(library(time)).
:- use_module(library(pairs)).
:- use_module(library(assoc)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- initialization(main, main).

main :-
    current_prolog_flag(argv, [Variant, Facts, QueryTimes, RunsA, TimeoutA]),
    atom_number(RunsA, Runs), atom_number(TimeoutA, Timeout),
    source_file(main, Self), file_directory_name(Self, Dir),
    atomic_list_concat([Dir, '/', Variant, '.pl'], Program),
    consult(Program),
    get_time(T0),
    load_files(Facts, [silent(true)]),
    load_files(QueryTimes, [silent(true)]),
    build_indexes,
    get_time(T1),
    Load is T1 - T0,
    format("load ~3f~n", [Load]),
    forall(member(Q, [q1, q2, q3, q4, q5]), run_query(Q, Runs, Timeout)).

run_query(Q, Runs, Timeout) :-
    upcase_atom(Q, Name),
    (   catch(time_runs(Q, Runs, Timeout, Times, Count), time_limit_exceeded, fail)
    ->  msort(Times, Sorted), length(Sorted, N), M is N // 2, nth0(M, Sorted, Median),
        format("~w ~3f ~w ~w~n", [Name, Median, Count, N])
    ;   format("~w timeout ~w - 0~n", [Name, Timeout])
    ),
    flush_output.

time_runs(_, 0, _, [], 0) :- !.
time_runs(Q, Runs, Timeout, [Ms|Times], Count) :-
    abolish_all_tables, garbage_collect,
    get_time(S),
    call_with_time_limit(Timeout, call(Q, Answers)),
    get_time(E),
    Ms is (E - S) * 1000.0,
    length(Answers, Count),
    Runs1 is Runs - 1,
    time_runs(Q, Runs1, Timeout, Times, _).
