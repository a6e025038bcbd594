"""Eigenvector correlation: the criterion by which the p-k iteration picks a mode's root.

The p-k method (:mod:`wingflutter.flutter.pk`) solves, at each speed, a system frozen at each
mode's reduced frequency and must pick, among its roots, the one that belongs to the mode. It
takes the root whose eigenvector correlates best with the mode's eigenvector at the previous
speed, by the modal assurance criterion

.. math::

    \\mathrm{MAC}_{ij} = \\frac{|y_i^H y_j|^2}{(y_i^H y_i)(y_j^H y_j)},

computed on the structural part of the state eigenvector with its velocity block divided by
:math:`|\\lambda|`, :math:`y = [\\phi, (\\lambda/|\\lambda|)\\phi]`. That scaling makes the two
members of a lightly damped conjugate pair nearly orthogonal (for :math:`\\lambda = i\\omega`,
:math:`y^H \\bar y = (1 + e^{-i\\pi})\\phi^H\\bar\\phi = 0`), so conjugates are never confused.
A penalty ``EIGENVALUE_WEIGHT`` times the eigenvalue distance relative to the largest
:math:`|\\lambda|` breaks ties where eigenvectors become parallel.

Branches of a sweep over a grid are tracked by continuation instead
(:mod:`wingflutter.numerics.continuation`).
"""

from __future__ import annotations

import numpy as np

EIGENVALUE_WEIGHT = 0.5


def correlation_vectors(eigenvalues: np.ndarray, eigenvectors: np.ndarray, n_dof: int, dof_scale=None) -> np.ndarray:
    """Vectors y = [phi, (lambda/|lambda|) phi] used for correlation, of length the structural share.

    Parameters
    ----------
    eigenvalues : ndarray (..., n)
    eigenvectors : ndarray (..., n_states, n), columns are eigenvectors.
    n_dof : int
        Number of structural coordinates (states ``[q, qdot, lag...]``).
    dof_scale : ndarray (n_dof,), optional
        Factors that make the coordinates commensurate (1/b [1/m] for a plunge h [m]), applied
        to both blocks, so that the correlation does not depend on the unit of length.
    """
    vec = eigenvectors.copy()
    if dof_scale is not None:
        factor = np.asarray(dof_scale, dtype=float)[:, None]
        vec[..., :n_dof, :] *= factor
        if vec.shape[-2] >= 2 * n_dof:
            vec[..., n_dof : 2 * n_dof, :] *= factor
    mag = np.abs(eigenvalues)
    scale = np.where(mag > 0.0, mag, 1.0)[..., None, :]
    vec[..., n_dof : 2 * n_dof, :] /= scale
    norm = np.linalg.norm(vec, axis=-2, keepdims=True)
    # Normalised by the whole state, so a branch's length is its structural share (1 without lag
    # states): an aerodynamic lag root correlates weakly with every structural mode.
    return vec[..., : 2 * n_dof, :] / np.where(norm > 0.0, norm, 1.0)
