"""Reports of a results folder: statistics, plots, pictures and the episode video."""
