% Belief program: 8 objects x 6 predicates, 3 'exactly c' constraints over per-object conjunctions
% (itl.benchmarking.workloads.make(8, 3, 6, seed=7), base + first utterance), as Theory.program_text
% plus query/1 for every atom.  Regenerate: python -m itl.benchmarking.workloads benchmarks/programs
% ProbLog's cost on files of this shape varies by two orders of magnitude with the constraints drawn;
% the `problog FILE` command (SDD, no auto-gc), 2-core machine, ProbLog 2.3.0, seeds 0..7:
%   0: 0.31 s, 1: 0.34 s, 2: 5.4 s, 3: 37.8 s (3.2 GB), 4: 0.26 s, 5: 2.9 s, 6: 0.70 s, 7: 4.6 s (421 MB).
% `itl infer` takes ~0.25 s on each (same output).  See `itl bench infer`.
0.8314::red(o1).
0.0723::blue(o1).
0.5350::green(o1).
0.7260::yellow(o1).
0.8195::white(o1).
0.4369::cube(o1).
0.6264::red(o2).
0.5061::blue(o2).
0.5425::green(o2).
0.3514::yellow(o2).
0.7985::white(o2).
0.9421::cube(o2).
0.4159::red(o3).
0.9170::blue(o3).
0.8006::green(o3).
0.2857::yellow(o3).
0.2276::white(o3).
0.8442::cube(o3).
0.0571::red(o4).
0.5592::blue(o4).
0.0820::green(o4).
0.9043::yellow(o4).
0.6477::white(o4).
0.5166::cube(o4).
0.1504::red(o5).
0.1882::blue(o5).
0.2407::green(o5).
0.3063::yellow(o5).
0.1311::white(o5).
0.6495::cube(o5).
0.4693::red(o6).
0.5941::blue(o6).
0.9098::green(o6).
0.6720::yellow(o6).
0.1465::white(o6).
0.2928::cube(o6).
0.4188::red(o7).
0.6640::blue(o7).
0.4597::green(o7).
0.2034::yellow(o7).
0.4826::white(o7).
0.4748::cube(o7).
0.1360::red(o8).
0.8351::blue(o8).
0.2922::green(o8).
0.8439::yellow(o8).
0.8329::white(o8).
0.8738::cube(o8).
% Counting constraints "the number of true arguments compares to K", used by the ProbLog text that
% itl.reasoning.render produces for ground Count formulas.
%
% A rendered constraint named Id defines its arguments as count_arg(Id, I) for I = 1..N and calls
% count_ge/3, count_le/3 or count_eq/3 with the number N of arguments.  ProbLog tables these
% predicates on their call pattern, so the ground program is the O(N*K) dynamic programme
%   ge(I, K) <-> (arg_I /\ ge(I-1, K-1)) \/ ge(I-1, K),   ge(_, 0) <-> true,   ge(I, K) <-> false if I < K
% and never the exponential disjunction over subsets.

% count_ge(Id, I, K): at least K of count_arg(Id, 1..I) are true.
count_ge(_, _, K) :- K =< 0.
count_ge(Id, I, K) :- K > 0, I >= K, I1 is I - 1, K1 is K - 1, count_arg(Id, I), count_ge(Id, I1, K1).
count_ge(Id, I, K) :- K > 0, I > K, I1 is I - 1, count_ge(Id, I1, K).

% count_le(Id, N, K): at most K of count_arg(Id, 1..N) are true.
count_le(Id, N, K) :- K1 is K + 1, \+ count_ge(Id, N, K1).

% count_eq(Id, N, K): exactly K of count_arg(Id, 1..N) are true.
count_eq(Id, N, K) :- count_ge(Id, N, K), K1 is K + 1, \+ count_ge(Id, N, K1).

count_arg(itl_delta_1__2,1) :- green(o1), white(o1).
count_arg(itl_delta_1__2,2) :- green(o2), white(o2).
count_arg(itl_delta_1__2,3) :- green(o3), white(o3).
count_arg(itl_delta_1__2,4) :- green(o4), white(o4).
count_arg(itl_delta_1__2,5) :- green(o5), white(o5).
count_arg(itl_delta_1__2,6) :- green(o6), white(o6).
count_arg(itl_delta_1__2,7) :- green(o7), white(o7).
count_arg(itl_delta_1__2,8) :- green(o8), white(o8).
itl_delta_1__1 :- count_eq(itl_delta_1__2,8,2).
itl_delta_1 :- itl_delta_1__1, cube(o3), cube(o4), white(o1).
evidence(itl_delta_1).

count_arg(itl_delta_2__2,1) :- yellow(o1), blue(o1).
count_arg(itl_delta_2__2,2) :- yellow(o2), blue(o2).
count_arg(itl_delta_2__2,3) :- yellow(o3), blue(o3).
count_arg(itl_delta_2__2,4) :- yellow(o4), blue(o4).
count_arg(itl_delta_2__2,5) :- yellow(o5), blue(o5).
count_arg(itl_delta_2__2,6) :- yellow(o6), blue(o6).
count_arg(itl_delta_2__2,7) :- yellow(o7), blue(o7).
count_arg(itl_delta_2__2,8) :- yellow(o8), blue(o8).
itl_delta_2__1 :- count_eq(itl_delta_2__2,8,3).
itl_delta_2 :- itl_delta_2__1, \+ blue(o6), \+ yellow(o4).
evidence(itl_delta_2).

count_arg(itl_delta_3__2,1) :- yellow(o1), white(o1).
count_arg(itl_delta_3__2,2) :- yellow(o2), white(o2).
count_arg(itl_delta_3__2,3) :- yellow(o3), white(o3).
count_arg(itl_delta_3__2,4) :- yellow(o4), white(o4).
count_arg(itl_delta_3__2,5) :- yellow(o5), white(o5).
count_arg(itl_delta_3__2,6) :- yellow(o6), white(o6).
count_arg(itl_delta_3__2,7) :- yellow(o7), white(o7).
count_arg(itl_delta_3__2,8) :- yellow(o8), white(o8).
itl_delta_3__1 :- count_eq(itl_delta_3__2,8,3).
itl_delta_3 :- itl_delta_3__1, \+ white(o3).
evidence(itl_delta_3).
query(red(o1)).
query(red(o2)).
query(red(o3)).
query(red(o4)).
query(red(o5)).
query(red(o6)).
query(red(o7)).
query(red(o8)).
query(blue(o1)).
query(blue(o2)).
query(blue(o3)).
query(blue(o4)).
query(blue(o5)).
query(blue(o6)).
query(blue(o7)).
query(blue(o8)).
query(green(o1)).
query(green(o2)).
query(green(o3)).
query(green(o4)).
query(green(o5)).
query(green(o6)).
query(green(o7)).
query(green(o8)).
query(yellow(o1)).
query(yellow(o2)).
query(yellow(o3)).
query(yellow(o4)).
query(yellow(o5)).
query(yellow(o6)).
query(yellow(o7)).
query(yellow(o8)).
query(white(o1)).
query(white(o2)).
query(white(o3)).
query(white(o4)).
query(white(o5)).
query(white(o6)).
query(white(o7)).
query(white(o8)).
query(cube(o1)).
query(cube(o2)).
query(cube(o3)).
query(cube(o4)).
query(cube(o5)).
query(cube(o6)).
query(cube(o7)).
query(cube(o8)).
