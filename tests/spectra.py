"""Spectrum comparison that holds on any BLAS kernel: eigenvalues are paired by matching, never by sorting.

Sorting complex eigenvalues orders them by real part first, so two equal spectra whose real parts
are round-off (-7e-15 against -5e-16) sort into different orders. The optimal assignment
(``scipy.optimize.linear_sum_assignment``) on the distances pairs each eigenvalue with its nearest
partner whatever order the solver returned them in.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment


def matched(got, want) -> tuple[np.ndarray, np.ndarray]:
    """``got`` and ``want`` (n,) reordered so that ``got[i]`` is the optimal partner of ``want[i]``."""
    got = np.asarray(got, dtype=complex).ravel()
    want = np.asarray(want, dtype=complex).ravel()
    assert got.shape == want.shape, f"spectra of different sizes: {got.size} and {want.size}"
    rows, cols = linear_sum_assignment(np.abs(got[:, None] - want[None, :]))
    return got[rows], want[cols]


def spectrum_distance(got, want) -> float:
    """Largest distance between matched eigenvalues of two spectra of equal size [same unit]."""
    a, b = matched(got, want)
    return float(np.max(np.abs(a - b))) if a.size else 0.0
