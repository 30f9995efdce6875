% Example user rules for a belief over the blocks domain (load with b.add_rules("kb/example_rules.pl")).
% Predicates the learner grounds (red, blue, cube, ...) are probabilistic facts of the belief program;
% these rules derive new atoms from them and add soft and hard knowledge.

% a derived predicate: every cube is a cuboid
cuboid(X) :- cube(X).

% a probabilistic rule: a cube is stackable with probability 0.9
0.9::stackable(X) :- cube(X).

% an atom with no arguments: the scene has a red cube
red_cube_present :- red(X), cube(X).

% a hard constraint: no object is both red and blue
colour_clash :- object(X), red(X), blue(X).
evidence(colour_clash, false).
