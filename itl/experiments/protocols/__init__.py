"""Protocols: one config per protocol on one base (the shared fields and their checks), the registry, the codec.

The rooms build on each other in this order: report, protocols, run, thesis (tests/test_imports.py).
"""
