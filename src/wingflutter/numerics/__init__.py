"""Numerical solvers of the core systems: eigenvalue continuation, exact stability boundaries."""
