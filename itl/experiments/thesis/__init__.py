"""The thesis's chapters as reproducible jobs: chapters 4, 5, 6, relational tasks, the worked example, separability.

The rooms build on each other in this order: report, protocols, run, thesis (tests/test_imports.py).
"""
