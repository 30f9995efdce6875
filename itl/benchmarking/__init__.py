"""Benchmark harness behind ``itl bench`` and benchmarks/: workloads, capped subprocesses, tables.

Modules: ``workloads`` (seeded belief-shaped programs and the committed program files), ``engine``
(itl vs ProbLog in- and whole-process, memory over many hypothetical updates; each ProbLog run in a
capped subprocess), ``scene`` (simulation + featurizer time per scene, executed pick-and-place).
Nothing in the library imports this package.
"""
