"""Protocols: one config per protocol, on one base (the shared fields and their checks)."""
