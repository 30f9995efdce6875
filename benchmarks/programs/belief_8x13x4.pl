% Belief program: 8 objects x 13 predicates, 4 'exactly c' constraints over per-object conjunctions
% (itl.benchmarking.workloads.make(8, 4, 13, seed=0), base + first utterance), as Theory.program_text.
0.3296::red(o1).
0.7604::blue(o1).
0.9113::green(o1).
0.6220::yellow(o1).
0.8934::white(o1).
0.2527::cube(o1).
0.4711::sphere(o1).
0.2064::cylinder(o1).
0.1789::cone(o1).
0.4250::dotted(o1).
0.2540::striped(o1).
0.4492::plain(o1).
0.4511::small(o1).
0.1235::red(o2).
0.7538::blue(o2).
0.7068::green(o2).
0.6350::yellow(o2).
0.4908::white(o2).
0.1484::cube(o2).
0.1570::sphere(o2).
0.0848::cylinder(o2).
0.5080::cone(o2).
0.0868::dotted(o2).
0.1387::striped(o2).
0.3382::plain(o2).
0.0805::small(o2).
0.6122::red(o3).
0.7332::blue(o3).
0.6594::green(o3).
0.2311::yellow(o3).
0.4335::white(o3).
0.0983::cube(o3).
0.5384::sphere(o3).
0.1497::cylinder(o3).
0.6420::cone(o3).
0.3307::dotted(o3).
0.3535::striped(o3).
0.1324::plain(o3).
0.1166::small(o3).
0.4041::red(o4).
0.5810::blue(o4).
0.0555::green(o4).
0.3201::yellow(o4).
0.3185::white(o4).
0.8945::cube(o4).
0.7773::sphere(o4).
0.5074::cylinder(o4).
0.2679::cone(o4).
0.1518::dotted(o4).
0.3981::striped(o4).
0.5902::plain(o4).
0.7757::small(o4).
0.1958::red(o5).
0.7983::blue(o5).
0.5325::green(o5).
0.7312::yellow(o5).
0.9080::white(o5).
0.3601::cube(o5).
0.7024::sphere(o5).
0.1604::cylinder(o5).
0.6564::cone(o5).
0.9282::dotted(o5).
0.2861::striped(o5).
0.8493::plain(o5).
0.4909::small(o5).
0.6282::red(o6).
0.3575::blue(o6).
0.0813::green(o6).
0.9408::yellow(o6).
0.2047::white(o6).
0.1954::cube(o6).
0.4952::sphere(o6).
0.4577::cylinder(o6).
0.9355::cone(o6).
0.8049::dotted(o6).
0.3995::striped(o6).
0.1826::plain(o6).
0.4256::small(o6).
0.3866::red(o7).
0.3328::blue(o7).
0.5532::green(o7).
0.2536::yellow(o7).
0.7627::white(o7).
0.2850::cube(o7).
0.8612::sphere(o7).
0.8063::cylinder(o7).
0.9088::cone(o7).
0.0938::dotted(o7).
0.7776::striped(o7).
0.4657::plain(o7).
0.9203::small(o7).
0.7047::red(o8).
0.5187::blue(o8).
0.6863::green(o8).
0.2650::yellow(o8).
0.6633::white(o8).
0.7537::cube(o8).
0.7080::sphere(o8).
0.3901::cylinder(o8).
0.6992::cone(o8).
0.4026::dotted(o8).
0.4511::striped(o8).
0.7240::plain(o8).
0.5307::small(o8).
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

count_arg(itl_delta_1__2,1) :- plain(o1), striped(o1).
count_arg(itl_delta_1__2,2) :- plain(o2), striped(o2).
count_arg(itl_delta_1__2,3) :- plain(o3), striped(o3).
count_arg(itl_delta_1__2,4) :- plain(o4), striped(o4).
count_arg(itl_delta_1__2,5) :- plain(o5), striped(o5).
count_arg(itl_delta_1__2,6) :- plain(o6), striped(o6).
count_arg(itl_delta_1__2,7) :- plain(o7), striped(o7).
count_arg(itl_delta_1__2,8) :- plain(o8), striped(o8).
itl_delta_1__1 :- count_eq(itl_delta_1__2,8,2).
itl_delta_1 :- itl_delta_1__1, green(o4), plain(o4), cube(o1).
evidence(itl_delta_1).

count_arg(itl_delta_2__2,1) :- red(o1), plain(o1).
count_arg(itl_delta_2__2,2) :- red(o2), plain(o2).
count_arg(itl_delta_2__2,3) :- red(o3), plain(o3).
count_arg(itl_delta_2__2,4) :- red(o4), plain(o4).
count_arg(itl_delta_2__2,5) :- red(o5), plain(o5).
count_arg(itl_delta_2__2,6) :- red(o6), plain(o6).
count_arg(itl_delta_2__2,7) :- red(o7), plain(o7).
count_arg(itl_delta_2__2,8) :- red(o8), plain(o8).
itl_delta_2__1 :- count_eq(itl_delta_2__2,8,2).
itl_delta_2 :- itl_delta_2__1, cube(o4), cube(o7), \+ dotted(o3).
evidence(itl_delta_2).

count_arg(itl_delta_3__2,1) :- cube(o1), white(o1).
count_arg(itl_delta_3__2,2) :- cube(o2), white(o2).
count_arg(itl_delta_3__2,3) :- cube(o3), white(o3).
count_arg(itl_delta_3__2,4) :- cube(o4), white(o4).
count_arg(itl_delta_3__2,5) :- cube(o5), white(o5).
count_arg(itl_delta_3__2,6) :- cube(o6), white(o6).
count_arg(itl_delta_3__2,7) :- cube(o7), white(o7).
count_arg(itl_delta_3__2,8) :- cube(o8), white(o8).
itl_delta_3__1 :- count_eq(itl_delta_3__2,8,2).
itl_delta_3 :- itl_delta_3__1, yellow(o4), \+ green(o8).
evidence(itl_delta_3).

count_arg(itl_delta_4__2,1) :- dotted(o1), cone(o1).
count_arg(itl_delta_4__2,2) :- dotted(o2), cone(o2).
count_arg(itl_delta_4__2,3) :- dotted(o3), cone(o3).
count_arg(itl_delta_4__2,4) :- dotted(o4), cone(o4).
count_arg(itl_delta_4__2,5) :- dotted(o5), cone(o5).
count_arg(itl_delta_4__2,6) :- dotted(o6), cone(o6).
count_arg(itl_delta_4__2,7) :- dotted(o7), cone(o7).
count_arg(itl_delta_4__2,8) :- dotted(o8), cone(o8).
itl_delta_4__1 :- count_eq(itl_delta_4__2,8,2).
itl_delta_4 :- itl_delta_4__1, yellow(o2).
evidence(itl_delta_4).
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
query(sphere(o1)).
query(sphere(o2)).
query(sphere(o3)).
query(sphere(o4)).
query(sphere(o5)).
query(sphere(o6)).
query(sphere(o7)).
query(sphere(o8)).
query(cylinder(o1)).
query(cylinder(o2)).
query(cylinder(o3)).
query(cylinder(o4)).
query(cylinder(o5)).
query(cylinder(o6)).
query(cylinder(o7)).
query(cylinder(o8)).
query(cone(o1)).
query(cone(o2)).
query(cone(o3)).
query(cone(o4)).
query(cone(o5)).
query(cone(o6)).
query(cone(o7)).
query(cone(o8)).
query(dotted(o1)).
query(dotted(o2)).
query(dotted(o3)).
query(dotted(o4)).
query(dotted(o5)).
query(dotted(o6)).
query(dotted(o7)).
query(dotted(o8)).
query(striped(o1)).
query(striped(o2)).
query(striped(o3)).
query(striped(o4)).
query(striped(o5)).
query(striped(o6)).
query(striped(o7)).
query(striped(o8)).
query(plain(o1)).
query(plain(o2)).
query(plain(o3)).
query(plain(o4)).
query(plain(o5)).
query(plain(o6)).
query(plain(o7)).
query(plain(o8)).
query(small(o1)).
query(small(o2)).
query(small(o3)).
query(small(o4)).
query(small(o5)).
query(small(o6)).
query(small(o7)).
query(small(o8)).
