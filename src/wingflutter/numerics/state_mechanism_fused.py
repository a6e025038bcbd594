"""The structural pair of :mod:`~wingflutter.numerics.state_mechanism` compiled into one loop over designs (``fast`` extra).

:func:`pair_near` computes, design by design in compiled code, what
:func:`wingflutter.numerics.state_mechanism._pair_near` computes with numpy array operations:
Newton's method on the 2 x 2 structural determinant with the lag states eliminated from each
guess (the same steps, :data:`~wingflutter.numerics.state_mechanism.NEWTON_STEPS` and
:data:`~wingflutter.numerics.state_mechanism.NEWTON_TOLERANCE`), the pair's eigenvectors, the
similarity that deflates it, and the two lower bounds of each root's distance to the lag roots
(the resolvent's Frobenius norm and Gershgorin's discs of the deflated lag block), with the same
tests. Every step is the scalar transcription of its numpy namesake, so the two paths give the
same roots and bounds up to round-off (``tests/numerics/test_state_mechanism.py`` checks them
equal); the numpy path iterates a root that has converged until its partner has too, which moves
it by round-off only.

Numba (``pip install "wingflutter[fast]"``) is optional: without it :data:`AVAILABLE` is False and
the numpy path runs. The compiled code is cached beside this module (numba's ``cache=True``); the
constants are arguments, so the cache holds none of them.
"""

from __future__ import annotations

import numpy as np

try:
    import numba
except ImportError:  # the fast extra is not installed: the numpy path runs
    numba = None

AVAILABLE = numba is not None
# Rows of one call from which the compiled kernels pay for numba's start in a process (its import and
# the load of the cached kernels, about 0.4 s): they save about 10 us per row and speed against the
# numpy path (eigvals of the whole spectrum), and a batch that makes calls this large makes at least
# its 16 coarse speeds of them, about 65,000 rows, 0.65 s. Once loaded, every call runs compiled.
MIN_ROWS = 4096
_state = {"loaded": False}


def worth(rows: int) -> bool:
    """True where a call of ``rows`` rows runs compiled: numba is installed, and the kernels are loaded
    in this process or the call is large enough to pay for loading them (:data:`MIN_ROWS`)."""
    return AVAILABLE and (_state["loaded"] or rows >= MIN_ROWS)


def _jit(func):
    """Compiled with numpy's floating-point semantics (a division by zero gives inf or NaN, never an error)."""
    return numba.njit(cache=True, error_model="numpy", nogil=True)(func)


def pair_near(a0, a1, a2, lam, vec, inv, rows, u, guess, *, steps: int, tolerance: float, real_root: float,
              double_root: float, condition: float, eps: float):
    """(roots (K, 2), lower bounds of their gaps (K, 2), found (K,)) of
    :func:`~wingflutter.numerics.state_mechanism._pair_near` for the systems ``rows`` (K,) of the stack,
    compiled (module docstring)."""
    count = rows.size
    roots = np.empty((count, 2), dtype=complex)
    outside = np.empty((count, 2))
    found = np.zeros(count, dtype=np.bool_)
    _kernel(*_contiguous(a0, a1, a2, lam, vec, inv, u, guess), np.ascontiguousarray(rows, dtype=np.intp), steps,
            tolerance, real_root, double_root, condition, eps, roots, outside, found)
    _state["loaded"] = True
    return roots, outside, found


def newton_roots(a0, a1, a2, lam, vec, inv, u, guess, *, steps: int, tolerance: float):
    """(roots (K, 2), converged (K, 2)) of :func:`~wingflutter.numerics.state_mechanism._newton_roots`, compiled."""
    count = a0.shape[0]
    roots = np.empty((count, 2), dtype=complex)
    converged = np.zeros((count, 2), dtype=np.bool_)
    _newton_kernel(*_contiguous(a0, a1, a2, lam, vec, inv, u, guess), steps, tolerance, roots, converged)
    _state["loaded"] = True
    return roots, converged


def _contiguous(a0, a1, a2, lam, vec, inv, u, guess):
    """The kernels' arguments as contiguous arrays of their types."""
    return tuple(np.ascontiguousarray(x, dtype=dtype) for x, dtype in zip(
        (a0, a1, a2, lam, vec, inv, u, guess), (float, float, float, complex, complex, complex, float, complex)))


def _terms(a0, a1, a2, lam, vec, inv, row, speed, at, g, h, j, poles):
    """A(u) of design ``row`` into ``at``, g = A_dz V, h = V^-1 A_zq, j = V^-1 A_zd and the lag poles u Lambda."""
    n = at.shape[0]
    m = n - 4
    for a in range(n):
        for b in range(n):
            at[a, b] = a0[row, a, b] + speed * a1[row, a, b] + speed * speed * a2[row, a, b]
    for i in range(m):
        poles[i] = speed * lam[row, i]
    for c in range(2):
        for i in range(m):
            total = 0j
            for b in range(m):
                total += at[2 + c, 4 + b] * vec[row, b, i]
            g[c, i] = total
    for i in range(m):
        for c in range(2):
            th = 0j
            tj = 0j
            for b in range(m):
                th += inv[row, i, b] * at[4 + b, c]
                tj += inv[row, i, b] * at[4 + b, 2 + c]
            h[i, c] = th
            j[i, c] = tj


def _scratch(n):
    """_terms's work arrays for systems of n states (4 structural, m = n - 4 lag): (at, g, h, j, poles)."""
    m = n - 4
    return (np.empty((n, n)), np.empty((2, m), dtype=np.complex128), np.empty((m, 2), dtype=np.complex128),
            np.empty((m, 2), dtype=np.complex128), np.empty(m, dtype=np.complex128))


def _newton_kernel(a0, a1, a2, lam, vec, inv, u, guess, steps, tolerance, roots, converged):
    at, g, h, j, poles = _scratch(a0.shape[1])
    for row in range(a0.shape[0]):
        _terms(a0, a1, a2, lam, vec, inv, row, u[row], at, g, h, j, poles)
        for r in range(2):
            roots[row, r], converged[row, r] = _newton(at, g, h, j, poles, guess[row, r], steps, tolerance)


def _kernel(a0, a1, a2, lam, vec, inv, u, guess, systems, steps, tolerance, real_root, double_root, condition, eps,
            roots, outside, found):
    count, n = systems.size, a0.shape[1]
    m = n - 4
    at, g, h, j, poles = _scratch(n)
    dm = np.empty((2, 2), dtype=np.complex128)
    w = np.empty((n, 4))
    w1 = np.empty((4, 4))
    w1_inv = np.empty((4, 4))
    k = np.empty((m, 4))
    p = np.empty((m, 2), dtype=np.complex128)
    coupling = np.empty((m, m), dtype=np.complex128)
    lag = np.empty(m, dtype=np.complex128)
    d = np.empty(m, dtype=np.complex128)
    gd = np.empty((2, m), dtype=np.complex128)
    radii = np.empty((2, m))
    centres = np.empty(m, dtype=np.complex128)
    x = np.empty(n, dtype=np.complex128)
    for row in range(count):
        design = systems[row]
        _terms(a0, a1, a2, lam, vec, inv, design, u[row], at, g, h, j, poles)
        ok = True
        for r in range(2):
            s, converged = _newton(at, g, h, j, poles, guess[row, r], steps, tolerance)
            roots[row, r] = s
            ok = ok and converged
        s0, s1 = roots[row, 0], roots[row, 1]
        scale = max(abs(s0), abs(s1))
        ok = (ok and s0.imag > real_root * scale and s1.imag > real_root * scale
              and abs(s0 - s1) > double_root * scale)
        # The eigenvectors x = [q, s q, V (r (h q + s j q))] and W = [Re x0, Im x0, Re x1, Im x1], unit columns.
        for r in range(2):
            s = roots[row, r]
            _determinant(at, g, h, j, poles, s, dm)
            if abs(dm[0, 0]) ** 2 + abs(dm[0, 1]) ** 2 >= abs(dm[1, 0]) ** 2 + abs(dm[1, 1]) ** 2:
                q0, q1 = dm[0, 1], -dm[0, 0]
            else:
                q0, q1 = dm[1, 1], -dm[1, 0]
            for i in range(m):
                lag[i] = (h[i, 0] * q0 + h[i, 1] * q1 + s * (j[i, 0] * q0 + j[i, 1] * q1)) / (s - poles[i])
            x[0], x[1], x[2], x[3] = q0, q1, s * q0, s * q1
            for a in range(m):
                total = 0j
                for i in range(m):
                    total += vec[design, a, i] * lag[i]
                x[4 + a] = total
            re, im = 0.0, 0.0
            for a in range(n):
                re += x[a].real ** 2
                im += x[a].imag ** 2
            re, im = np.sqrt(re), np.sqrt(im)
            for a in range(n):
                w[a, 2 * r] = x[a].real / re
                w[a, 2 * r + 1] = x[a].imag / im
        for a in range(4):
            for b in range(4):
                w1[a, b] = w[a, b]
        regular = _inverse4(w1, w1_inv)
        for a in range(m):
            for b in range(4):
                total = 0.0
                for c in range(4):
                    total += w[4 + a, c] * w1_inv[c, b]
                k[a, b] = total
        # kappa_1(T) = |T|_1 |T^-1|_1, T^-1 = [[W_1^-1, 0], [-K, I]].
        t_norm, t_inv_norm = 1.0, 1.0
        for b in range(4):
            col, col_inv = 0.0, 0.0
            for a in range(n):
                col += abs(w[a, b])
            for a in range(4):
                col_inv += abs(w1_inv[a, b])
            for a in range(m):
                col_inv += abs(k[a, b])
            t_norm = max(t_norm, col)
            t_inv_norm = max(t_inv_norm, col_inv)
        kappa = t_norm * t_inv_norm
        a_norm = 0.0
        for b in range(n):
            col = 0.0
            for a in range(n):
                col += abs(at[a, b])
            a_norm = max(a_norm, col)
        round_off = eps * kappa * a_norm
        # The lag block in V's basis, U Lambda - P G.
        for i in range(m):
            for c in range(2):
                total = 0j
                for b in range(m):
                    total += inv[design, i, b] * k[b, 2 + c]
                p[i, c] = total
        for i in range(m):
            for b in range(m):
                coupling[i, b] = p[i, 0] * g[0, b] + p[i, 1] * g[1, b]
        # Gershgorin's discs of the rows and of the columns (the same for both roots).
        for i in range(m):
            radius_row, radius_col = 0.0, 0.0
            for b in range(m):
                if b != i:
                    radius_row += _modulus(coupling[i, b])
                    radius_col += _modulus(coupling[b, i])
            radii[0, i], radii[1, i] = radius_row, radius_col
            centres[i] = poles[i] - coupling[i, i]
        finite = True
        for r in range(2):
            s = roots[row, r]
            # 1 / |resolvent|_F by Woodbury: (D - PG - s)^-1 = Dinv + Dinv P S^-1 G Dinv, S = I - G Dinv P.
            for i in range(m):
                d[i] = 1.0 / (poles[i] - s)
            s00, s01, s10, s11 = 1.0 + 0j, 0j, 0j, 1.0 + 0j
            for i in range(m):
                s00 -= g[0, i] * d[i] * p[i, 0]
                s01 -= g[0, i] * d[i] * p[i, 1]
                s10 -= g[1, i] * d[i] * p[i, 0]
                s11 -= g[1, i] * d[i] * p[i, 1]
            det = s00 * s11 - s01 * s10
            i00, i01, i10, i11 = s11 / det, -s01 / det, -s10 / det, s00 / det
            for b in range(m):
                gd[0, b], gd[1, b] = g[0, b] * d[b], g[1, b] * d[b]
            total = 0.0
            for a in range(m):
                xa0, xa1 = d[a] * p[a, 0], d[a] * p[a, 1]
                za0, za1 = xa0 * i00 + xa1 * i10, xa0 * i01 + xa1 * i11
                for b in range(m):
                    value = za0 * gd[0, b] + za1 * gd[1, b]
                    if a == b:
                        value += d[a]
                    total += value.real * value.real + value.imag * value.imag
            smallest = 1.0 / np.sqrt(total)
            rows_reach, cols_reach = np.inf, np.inf
            for i in range(m):
                distance = _modulus(s - centres[i])
                rows_reach = min(rows_reach, distance - radii[0, i])
                cols_reach = min(cols_reach, distance - radii[1, i])
            gap = max(max(smallest, max(rows_reach, cols_reach)) - round_off, 0.0)
            other = roots[row, 1 - r]
            gap = min(gap, min(2.0 * abs(s.imag), _modulus(s - np.conj(other))))
            outside[row, r] = gap
            finite = finite and np.isfinite(gap)
        found[row] = ok and regular and kappa <= condition and finite


def _modulus(z):
    """|z| as sqrt(re^2 + im^2) (the numpy path's ``abs`` to round-off; no overflow at these magnitudes)."""
    return np.sqrt(z.real * z.real + z.imag * z.imag)


def _newton(at, g, h, j, poles, s, steps, tolerance):
    """One root of det D(s) from ``s`` and whether its last step was below ``tolerance`` relative."""
    m = poles.shape[0]
    converged = False
    for _ in range(steps):
        d00 = s * s - s * at[2, 2] - at[2, 0]
        d01 = -s * at[2, 3] - at[2, 1]
        d10 = -s * at[3, 2] - at[3, 0]
        d11 = s * s - s * at[3, 3] - at[3, 1]
        e00 = 2.0 * s - at[2, 2]
        e01 = -at[2, 3] + 0j
        e10 = -at[3, 2] + 0j
        e11 = 2.0 * s - at[3, 3]
        for i in range(m):
            r = 1.0 / (s - poles[i])
            ah0, ah1 = h[i, 0] + s * j[i, 0], h[i, 1] + s * j[i, 1]
            bh0, bh1 = (h[i, 0] + poles[i] * j[i, 0]) * r * r, (h[i, 1] + poles[i] * j[i, 1]) * r * r
            d00 -= g[0, i] * ah0 * r
            d01 -= g[0, i] * ah1 * r
            d10 -= g[1, i] * ah0 * r
            d11 -= g[1, i] * ah1 * r
            e00 += g[0, i] * bh0
            e01 += g[0, i] * bh1
            e10 += g[1, i] * bh0
            e11 += g[1, i] * bh1
        f = d00 * d11 - d01 * d10
        df = e00 * d11 + d00 * e11 - e01 * d10 - d01 * e10
        step = f / df
        s = s - step
        converged = abs(step) <= tolerance * abs(s)
        if converged or not np.isfinite(s.real + s.imag):
            break
    return s, converged and np.isfinite(s.real + s.imag)


def _determinant(at, g, h, j, poles, s, dm):
    """D(s) (2, 2) of :func:`_newton` into ``dm``."""
    dm[0, 0] = s * s - s * at[2, 2] - at[2, 0]
    dm[0, 1] = -s * at[2, 3] - at[2, 1]
    dm[1, 0] = -s * at[3, 2] - at[3, 0]
    dm[1, 1] = s * s - s * at[3, 3] - at[3, 1]
    for i in range(poles.shape[0]):
        r = 1.0 / (s - poles[i])
        for c in range(2):
            for e in range(2):
                dm[c, e] -= g[c, i] * (h[i, e] + s * j[i, e]) * r


def _inverse4(a, out):
    """The inverse of the 4 x 4 ``a`` into ``out`` by Gauss-Jordan elimination with partial pivoting; False
    (and NaN) where a pivot is zero or not finite."""
    work = np.empty((4, 8))
    for r in range(4):
        for c in range(4):
            work[r, c] = a[r, c]
            work[r, 4 + c] = 1.0 if r == c else 0.0
    for c in range(4):
        pivot = c
        for r in range(c + 1, 4):
            if abs(work[r, c]) > abs(work[pivot, c]):
                pivot = r
        if not (abs(work[pivot, c]) > 0.0 and np.isfinite(work[pivot, c])):
            out[:, :] = np.nan
            return False
        if pivot != c:
            for e in range(8):
                work[c, e], work[pivot, e] = work[pivot, e], work[c, e]
        scale = 1.0 / work[c, c]
        for e in range(8):
            work[c, e] *= scale
        for r in range(4):
            if r != c:
                factor = work[r, c]
                for e in range(8):
                    work[r, e] -= factor * work[c, e]
    for r in range(4):
        for c in range(4):
            out[r, c] = work[r, 4 + c]
    return True


if AVAILABLE:
    _modulus = _jit(_modulus)
    _terms = _jit(_terms)
    _scratch = _jit(_scratch)
    _newton = _jit(_newton)
    _newton_kernel = _jit(_newton_kernel)
    _determinant = _jit(_determinant)
    _inverse4 = _jit(_inverse4)
    _kernel = _jit(_kernel)
