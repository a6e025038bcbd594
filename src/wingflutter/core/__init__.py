"""Data types shared by every layer: systems, sweeps, tolerances, input validation."""
