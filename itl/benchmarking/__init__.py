"""Benchmark harness behind ``itl bench`` and benchmarks/: workloads, capped subprocesses, tables.

Modules: ``workloads`` (seeded belief-shaped programs and the committed program files),
``sandbox`` (capped subprocesses: wall-clock cap, RLIMIT_AS, exact peak RSS), ``engine`` (itl vs
ProbLog in-process, memory over many hypothetical updates, MAP with the tie rule), ``infer``
(whole processes, ``problog FILE`` vs ``itl infer FILE``), ``peers`` / ``peer_workloads`` / ``peer_bench``
(``itl bench infer --peers``: ProbLog and aspmc beside itl on chapter-4 beliefs and classic programs, whole
and in process), ``tables`` (table cells, JSON rows),
``scene`` (simulation + featurizer time per scene, executed pick-and-place).  Nothing in the
library imports this package.
"""
