"""Reports of a results folder: statistics, plots, pictures, the thesis's findings beside ours, atomic files.

The rooms build on each other in this order: report, protocols, run, thesis (tests/test_imports.py).
"""
