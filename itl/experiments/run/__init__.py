"""Running an experiment: the runner, its executors, resume, shutdown, atomic files, sweeps."""
