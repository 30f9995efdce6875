"""Running an experiment: the runner, its executors, resume, shutdown, sweeps; one episode to watch.

The rooms build on each other in this order: report, protocols, run, thesis (tests/test_imports.py).
"""
