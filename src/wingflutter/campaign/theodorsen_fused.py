"""The p-k root tracking of the Theodorsen batch compiled into one loop over designs (the ``fast`` extra).

:func:`track_roots` computes, design by design in compiled code, what
:func:`wingflutter.numerics.pk_batch.track_roots` computes with numpy array operations: the
continuation of both p-k roots along every design's speeds, each step predicted by the cubic
through the last two roots and their tangents, corrected by Newton on det F of the p-k matrix
(:func:`~wingflutter.numerics.harmonic_batch.pk_determinant`, with Theodorsen's C(k) of
:func:`~wingflutter.aero.theodorsen_function.theodorsen` and dC/dk of
:func:`~wingflutter.aero.theodorsen_function.theodorsen_derivative`), halved where a correction
fails, with the same tests (:data:`~wingflutter.numerics.pk_batch.NEWTON_LIMIT`,
:data:`~wingflutter.numerics.pk_batch.STOP`, :data:`~wingflutter.numerics.pk_continuation.CONTRACTION`,
:data:`~wingflutter.numerics.pk_continuation.CAPTURE`, :data:`~wingflutter.numerics.pk_batch.COINCIDENT`,
:func:`~wingflutter.numerics.pk_batch.step_floor`). Every function here is the scalar
transcription of its numpy namesake (with the divisions common to the four matrix entries done
once), so the two paths give the same roots up to round-off
(``tests/campaign/test_theodorsen_fused.py`` checks the roots, separations and labels equal).
:func:`search` runs the Theodorsen batch's whole search of the closest separation in the same loop
(``theodorsen_batch._search``: :func:`~wingflutter.numerics.harmonic_batch.rest_roots`, the
tracking over the coarse, fine and last grids, :func:`~wingflutter.numerics.pk_batch.closest_separation`
and :func:`~wingflutter.numerics.pk_batch.hermite_minimum` of one design each), so that no array
is made between the tracking's calls.

C(k) calls scipy's own Bessel functions (``scipy.special.cython_special``: Cephes ``j0``, ``j1``,
``y0``, ``y1`` up to k = 30 and AMOS ``hankel2`` above, the switches and series of
:func:`~wingflutter.aero.theodorsen_function.theodorsen`). ``hankel2`` returns a C ``double
complex``, which numba's foreign-function types cannot declare: it is called through an LLVM
signature of the System V (x86-64) and AAPCS64 (arm64) conventions, which pass and return a
``double complex`` as two doubles; elsewhere (Windows) :data:`AVAILABLE` is False.

Numba (``pip install "wingflutter[fast]"``) is optional: without it :data:`AVAILABLE` is False and
the numpy path runs. The compiled code is cached beside this module (numba's ``cache=True``; the Bessel functions'
addresses are arguments, so the cache holds none, and so are the tests' constants, which it would
not see change), so only the first run on a machine pays the
compilation (about ten seconds); a process's first call still pays numba's own start.
"""

from __future__ import annotations

import math
import platform
import sys

import numpy as np

from wingflutter.numerics.harmonic_batch import SectionArrays
from wingflutter.numerics import pk_batch, pk_continuation, pk_fold
from wingflutter.numerics.pk_batch import Tracked

try:
    import numba
except ImportError:  # the fast extra is not installed: the numpy path runs
    numba = None

# The calling conventions under which a C double complex is two doubles in registers (module docstring).
_ABI = sys.platform != "win32" and platform.machine().lower() in ("x86_64", "amd64", "aarch64", "arm64")
AVAILABLE = numba is not None and _ABI

# theodorsen_function's switches and series, read from that module so that they are defined once.
if AVAILABLE:
    from wingflutter.aero import theodorsen_function as _tf

    _SMALL_K = _tf._SMALL_K
    _LARGE_K = _tf._LARGE_K
    _REAL_BESSEL_K = _tf._REAL_BESSEL_K
    _A0, _A1, _A2, _A3, _A4, _A5 = (complex(a) for a in _tf._ASYMPTOTIC_COEFFICIENTS)
    _LOG2 = math.log(2.0)
    _EULER = float(np.euler_gamma)


def _jit(func):
    """Compiled with numpy's floating-point semantics (a division by zero gives inf or NaN, never an error)."""
    return numba.njit(cache=True, error_model="numpy", nogil=True)(func)


if AVAILABLE:
    from llvmlite import ir
    from numba.core import types
    from numba.extending import get_cython_function_address, intrinsic

    # The functions' addresses are passed to the kernel at run time, not compiled into it, so that
    # its cached machine code holds no address of this process.
    ADDRESSES = np.array([get_cython_function_address("scipy.special.cython_special", name)
                          for name in ("j0", "j1", "y0", "y1", "hankel2")], np.int64)

    @intrinsic
    def _real(typingctx, address, x):
        """The Cephes function ``double f(double, int)`` at ``address`` of x."""
        def codegen(context, builder, signature, args):
            d = ir.DoubleType()
            fnty = ir.FunctionType(d, [d, ir.IntType(32)])
            function = builder.inttoptr(args[0], fnty.as_pointer())
            return builder.call(function, [args[1], ir.Constant(ir.IntType(32), 0)])
        return types.float64(types.int64, types.float64), codegen

    @intrinsic
    def _hankel2(typingctx, address, order, x):
        """scipy.special.hankel2(order, x) of a real x: ``double complex hankel2(double, double complex, int)``."""
        def codegen(context, builder, signature, args):
            d = ir.DoubleType()
            fnty = ir.FunctionType(ir.LiteralStructType([d, d]), [d, d, d, ir.IntType(32)])
            function = builder.inttoptr(args[0], fnty.as_pointer())
            value = builder.call(function, [args[1], args[2], ir.Constant(d, 0.0), ir.Constant(ir.IntType(32), 0)])
            out = context.make_complex(builder, types.complex128)
            out.real = builder.extract_value(value, 0)
            out.imag = builder.extract_value(value, 1)
            return out._getvalue()
        return types.complex128(types.int64, types.float64, types.float64), codegen

    @_jit
    def _theodorsen(fn, k):
        # theodorsen_function.theodorsen of one real k.
        m = abs(k)
        if m == 0.0:
            c = 1.0 + 0.0j
        elif m < _SMALL_K:
            c = 1.0 - 0.5 * math.pi * m + 1j * m * (math.log(m) - _LOG2 + _EULER)
        elif m >= _LARGE_K:
            inverse = 1.0 / m
            c = 0.0j
            for coefficient in (_A5, _A4, _A3, _A2, _A1, _A0):
                c = c * inverse + coefficient
        elif m <= _REAL_BESSEL_K:
            h1 = _real(fn[1], m) - 1j * _real(fn[3], m)
            c = h1 / (h1 + 1j * (_real(fn[0], m) - 1j * _real(fn[2], m)))
        else:
            h1 = _hankel2(fn[4], 1.0, m)
            c = h1 / (h1 + 1j * _hankel2(fn[4], 0.0, m))
        if k < 0.0:
            c = c.conjugate()
        return c

    @_jit
    def _mixed(x11, x12, x21, x22, y11, y12, y21, y22):
        # harmonic_batch.mixed_determinant.
        return x11 * y22 + x22 * y11 - x12 * y21 - x21 * y12

    @_jit
    def _entry(sec, e, p, pp, terms, rot):
        # Entry e (row-major) of pk_determinant's F, F_sigma, F_omega and F_U; terms: _determinant's
        # scalars, computed once for the four entries.
        k, k2, cf, cg, cg_k, dcf, dq_cs, dq_cr, cd, ck, half_rho_b, rho_u, b_u, k_u = terms
        mass, stiffness = sec[3 + e], sec[7 + e]
        q_m, q_r, q_cr, q_cs = sec[11 + e], sec[15 + e], sec[19 + e], sec[23 + e]
        q_real = -k2 * q_m - k * cg * q_cr + cf * q_cs
        q_imag_k = q_r + cf * q_cr + cg_k * q_cs
        dq_real = -2.0 * k * q_m - dq_cr * q_cr + dcf * q_cs
        dq_imag_k = dcf * q_cr + dq_cs * q_cs
        d_eff = -cd * q_imag_k
        f = pp * mass + p * d_eff + stiffness * rot - ck * q_real
        f_k = -p * cd * dq_imag_k - ck * dq_real
        f_sigma = 2.0 * p * mass + d_eff
        f_omega = 1j * f_sigma + b_u * f_k
        f_speed = -p * half_rho_b * q_imag_k - rho_u * q_real - k_u * f_k
        return f, f_sigma, f_omega, f_speed

    @_jit
    def _determinant(fn, sec, p, speed):
        # harmonic_batch.pk_determinant of one root p at one speed; sec: the design's row of _pack.
        b, rho = sec[0], sec[1]
        inverse_u = 1.0 / speed
        k = p.imag * b * inverse_u
        inverse_k = 1.0 / k
        c = _theodorsen(fn, k)
        dc = 1j * (2.0 * c - 1.0) - c * (1.0 - c) * inverse_k
        cg_k = c.imag * inverse_k
        terms = (k, k * k, c.real, c.imag, cg_k, dc.real, (dc.imag - cg_k) * inverse_k, c.imag + k * dc.imag,
                 0.5 * rho * b * speed, 0.5 * rho * speed * speed, 0.5 * rho * b, rho * speed, b * inverse_u,
                 k * inverse_u)
        rot = 1.0 + 1j * sec[2]
        pp = p * p
        f11, s11, w11, u11 = _entry(sec, 0, p, pp, terms, rot)
        f12, s12, w12, u12 = _entry(sec, 1, p, pp, terms, rot)
        f21, s21, w21, u21 = _entry(sec, 2, p, pp, terms, rot)
        f22, s22, w22, u22 = _entry(sec, 3, p, pp, terms, rot)
        return (0.5 * _mixed(f11, f12, f21, f22, f11, f12, f21, f22),
                _mixed(f11, f12, f21, f22, s11, s12, s21, s22),
                _mixed(f11, f12, f21, f22, w11, w12, w21, w22),
                _mixed(f11, f12, f21, f22, u11, u12, u21, u22))

    @_jit
    def _square(z):
        # pk_batch._square: the tests compare squared distances.
        return z.real * z.real + z.imag * z.imag

    @_jit
    def _correct(fn, tests, sec, speed, pred):
        # pk_batch._correct of one root: (root, tangent dp/dU, converged).
        p = pred
        dp = 0.0j
        previous = math.inf
        for _ in range(int(tests[0])):
            r, r_s, r_w, r_u = _determinant(fn, sec, p, speed)
            re_s, re_w, im_s, im_w = r_s.real, r_w.real, r_s.imag, r_w.imag
            inverse = 1.0 / (re_s * im_w - re_w * im_s)
            ds = -(im_w * r.real - re_w * r.imag) * inverse
            dw = -(-im_s * r.real + re_s * r.imag) * inverse
            dp = (-(im_w * r_u.real - re_w * r_u.imag) + 1j * (im_s * r_u.real - re_s * r_u.imag)) * inverse
            new = p + ds + 1j * dw
            p = new
            length = ds * ds + dw * dw
            finite = math.isfinite(new.real) and math.isfinite(new.imag) and new.imag > 0.0
            converged = finite and length <= tests[1] * tests[1] * _square(new)
            if converged:
                return p, dp, True
            if not finite or length > tests[2] * tests[2] * previous:
                return p, dp, False
            previous = length
        return p, dp, False

    @_jit
    def _arc_jacobian(r_s, r_w, r_u, unit, unit_u):
        # pk_fold._jacobian of one point: the rows (Re, Im) of [r_s, r_w, r_u] in the scaled coordinates.
        a, b, c = r_s * unit, r_w * unit, r_u * unit_u
        return a.real, b.real, c.real, a.imag, b.imag, c.imag

    @_jit
    def _arc_tangent(j00, j01, j02, j10, j11, j12):
        # pk_fold._tangent of one point: the unit cross product of the Jacobian's rows.
        t0, t1, t2 = j01 * j12 - j02 * j11, j02 * j10 - j00 * j12, j00 * j11 - j01 * j10
        norm = math.sqrt(t0 * t0 + t1 * t1 + t2 * t2)
        return t0 / norm, t1 / norm, t2 / norm

    @_jit
    def _det3(a00, a01, a02, a10, a11, a12, a20, a21, a22):
        return a00 * (a11 * a22 - a12 * a21) - a01 * (a10 * a22 - a12 * a20) + a02 * (a10 * a21 - a11 * a20)

    @_jit
    def _arc_correct(fn, tests, sec, x0, x1, x2, t0, t1, t2, unit, unit_u):
        # pk_fold._correct of one point: (converged, the point, its last Jacobian's six entries).
        y0, y1, y2 = x0, x1, x2
        j = (math.nan, math.nan, math.nan, math.nan, math.nan, math.nan)
        previous = math.inf
        for _ in range(int(tests[0])):
            p, u = complex(y0 * unit, y1 * unit), y2 * unit_u
            if not (p.imag > 0.0 and u > 0.0):
                return False, y0, y1, y2, j
            r, r_s, r_w, r_u = _determinant(fn, sec, p, u)
            j = _arc_jacobian(r_s, r_w, r_u, unit, unit_u)
            e0, e1, e2 = -r.real, -r.imag, -(t0 * (y0 - x0) + t1 * (y1 - x1) + t2 * (y2 - x2))
            det = _det3(j[0], j[1], j[2], j[3], j[4], j[5], t0, t1, t2)
            d0 = _det3(e0, j[1], j[2], e1, j[4], j[5], e2, t1, t2) / det
            d1 = _det3(j[0], e0, j[2], j[3], e1, j[5], t0, e2, t2) / det
            d2 = _det3(j[0], j[1], e0, j[3], j[4], e1, t0, t1, e2) / det
            length = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
            if not (math.isfinite(length) and length <= tests[5] * previous):
                return False, y0, y1, y2, j
            y0, y1, y2 = y0 + d0, y1 + d1, y2 + d2
            previous = length
            if length <= tests[1]:
                return True, y0, y1, y2, j
        return False, y0, y1, y2, j

    @_jit
    def _past_fold(fn, tests, sec, speed, p, target):
        # pk_fold.past_fold of one point on det F (pk_batch._past_fold): (guess at target, found).
        arc_length, max_step, max_steps, first_step, step_floor = tests[6], tests[7], tests[8], tests[9], tests[10]
        unit, unit_u = abs(p), max(abs(speed), abs(target))
        x0, x1, x2 = p.real / unit, p.imag / unit, speed / unit_u
        _, r_s, r_w, r_u = _determinant(fn, sec, p, speed)
        j = _arc_jacobian(r_s, r_w, r_u, unit, unit_u)
        t0, t1, t2 = _arc_tangent(j[0], j[1], j[2], j[3], j[4], j[5])
        if not (math.isfinite(t0) and math.isfinite(t1) and math.isfinite(t2)):
            return complex(math.nan, math.nan), False
        if t2 < 0.0:
            t0, t1, t2 = -t0, -t1, -t2
        step = max_step * first_step
        travelled = 0.0
        for _ in range(int(max_steps)):
            ok, y0, y1, y2, j = _arc_correct(fn, tests, sec, x0 + step * t0, x1 + step * t1, x2 + step * t2,
                                             t0, t1, t2, unit, unit_u)
            if not ok:
                step *= 0.5
                if step < max_step * step_floor:
                    break
                continue
            if not (y1 > 0.0 and y2 > 0.0):
                break
            n0, n1, n2 = _arc_tangent(j[0], j[1], j[2], j[3], j[4], j[5])
            if n0 * t0 + n1 * t1 + n2 * t2 < 0.0:
                n0, n1, n2 = -n0, -n1, -n2
            if y2 * unit_u >= target:
                s = (target / unit_u - x2) / (y2 - x2)
                return complex((x0 + s * (y0 - x0)) * unit, (x1 + s * (y1 - x1)) * unit), True
            travelled += math.sqrt((y0 - x0) ** 2 + (y1 - x1) ** 2 + (y2 - x2) ** 2)
            x0, x1, x2, t0, t1, t2 = y0, y1, y2, n0, n1, n2
            step = min(2.0 * step, max_step)
            if travelled >= arc_length:
                break
        return complex(math.nan, math.nan), False

    @_jit
    def _track(fn, tests, sec, start, slopes, speeds, floor, roots, tangents, lost, last_speed, last_roots, folds):
        # pk_batch.track_roots of one design (module docstring of pk_batch): a branch that fails at the
        # smallest step is continued past its fold where it can (_past_fold), and the tracking goes on
        # from the speed past it as pk_batch._resume does.
        count = speeds.size
        roots[0, 0], roots[0, 1] = start[0], start[1]
        tangents[0, 0], tangents[0, 1] = slopes[0], slopes[1]
        p0, p1 = start[0], start[1]
        dp0, dp1 = slopes[0], slopes[1]
        c0, c1, e0, e1 = 0.0j, 0.0j, 0.0j, 0.0j
        u = speeds[0]
        column = 1
        step = speeds[min(1, count - 1)] - speeds[0]
        bad = math.inf
        active = count > 1
        while active:
            target = speeds[column]
            u1 = min(u + step, target, bad)
            h = u1 - u
            pred0 = p0 + h * (dp0 + h * (c0 + h * e0))
            pred1 = p1 + h * (dp1 + h * (c1 + h * e1))
            q0, dq0, ok0 = _correct(fn, tests, sec, u1, pred0)
            q1, dq1, ok1 = _correct(fn, tests, sec, u1, pred1)
            gap = tests[3] * tests[3] * _square(pred0 - pred1)
            ok0 = ok0 and _square(q0 - pred0) <= gap
            ok1 = ok1 and _square(q1 - pred1) <= gap
            apart = _square(q0 - q1) > tests[4] * tests[4] * max(_square(q0), _square(q1))
            ok0, ok1 = ok0 and apart, ok1 and apart
            if ok0 and ok1:
                if h > 0.0:
                    a0, a1 = (p0 - q0 + h * dq0) / h**2, (p1 - q1 + h * dq1) / h**2
                    b0, b1 = (dp0 - dq0) / h, (dp1 - dq1) / h
                    c0, c1 = 3.0 * a0 + b0, 3.0 * a1 + b1
                    e0, e1 = (2.0 * a0 + b0) / h, (2.0 * a1 + b1) / h
                else:
                    c0, c1, e0, e1 = 0.0j, 0.0j, 0.0j, 0.0j
                p0, p1, dp0, dp1, u = q0, q1, dq0, dq1, u1
                if u1 >= bad:
                    bad = math.inf
                if u1 >= target:
                    roots[column, 0], roots[column, 1] = p0, p1
                    tangents[column, 0], tangents[column, 1] = dp0, dp1
                    column += 1
                    active = column < count
                if active:
                    step = min(2.0 * step if step > 0.0 else math.inf, speeds[column] - speeds[column - 1])
            else:
                bad = min(bad, u1)
                step = 0.5 * h
                if step < floor:
                    g0, found0 = (q0, True) if ok0 else _past_fold(fn, tests, sec, u, p0, u1)
                    g1, found1 = (q1, True) if ok1 else _past_fold(fn, tests, sec, u, p1, u1)
                    past = found0 and found1
                    if past:
                        n0, nd0, past0 = _correct(fn, tests, sec, u1, g0)
                        n1, nd1, past1 = _correct(fn, tests, sec, u1, g1)
                        past = past0 and past1 and (
                            _square(n0 - n1) > tests[4] * tests[4] * max(_square(n0), _square(n1)))
                    if past:
                        # As pk_batch._resume: from the speed past the fold, the roots there and a new
                        # prediction, with the grid's next speed as the first step.
                        p0, p1, dp0, dp1, u = n0, n1, nd0, nd1, u1
                        c0, c1, e0, e1 = 0.0j, 0.0j, 0.0j, 0.0j
                        bad = math.inf
                        folds[column] = True
                        step = speeds[column] - u1
                    else:
                        lost[0], lost[1] = not ok0, not ok1
                        active = False
        last_speed[0] = u
        last_roots[0], last_roots[1] = p0, p1

    @_jit
    def _track_all(fn, tests, packed, start, slopes, speeds, floor, roots, tangents, lost, last_speed, last_roots,
                   folds):
        for i in range(packed.shape[0]):
            _track(fn, tests, packed[i], start[i], slopes[i], speeds[i], floor[i], roots[i], tangents[i], lost[i],
                   last_speed[i:i + 1], last_roots[i], folds[i])


    @_jit
    def _fmin(x, y):
        # np.fmin of two floats: the other where one is NaN.
        if x != x:
            return y
        if y != y:
            return x
        return min(x, y)

    @_jit
    def _separation(speeds, roots, lost, last_speed, last_roots, folds, first):
        # pk_batch.closest_separation of one design: (separation, column of the grid minimum).
        count = speeds.size
        smallest = math.inf
        column = first
        crossing = False
        previous = math.nan
        last_difference = math.nan
        last_column = first
        for j in range(first, count):
            w0, w1 = roots[j, 0].imag, roots[j, 1].imag
            if math.isfinite(w0) and math.isfinite(w1):
                difference = w0 - w1
                ratio = (difference / (w0 + w1)) ** 2
                last_difference = difference
                last_column = j
            else:
                difference, ratio = math.nan, math.inf
            if j > first and difference * previous <= 0.0 and not folds[j]:
                crossing = True
            previous = difference
            if ratio < smallest:
                smallest, column = ratio, j
        ends = (lost[0] or lost[1]) and last_speed >= speeds[first]
        end0, end1 = last_roots[0].imag, last_roots[1].imag
        end_difference = end0 - end1
        end_ratio = (end_difference / (end0 + end1)) ** 2 if ends else math.inf
        after = folds[min(last_column + 1, count - 1)]
        crossing = crossing or (ends and not after and last_difference * end_difference <= 0.0)
        best = _fmin(smallest, end_ratio if math.isfinite(end_ratio) else math.inf)
        if crossing:
            return 0.0, column
        return (2.0 * math.sqrt(best) if math.isfinite(best) else math.nan), column

    @_jit
    def _hermite(speeds, roots, slopes, column, first, samples, basis):
        # pk_batch.hermite_minimum of one design: (speed, grid column below it).
        last = speeds.size - 1
        smallest = math.inf
        speed, start = math.nan, first
        for side in range(2):
            lower = max(column - 1, first) if side == 0 else column
            upper = column if side == 0 else min(column + 1, last)
            u0, u1 = speeds[lower], speeds[upper]
            h = u1 - u0
            for s in range(samples.size):
                w0 = (roots[lower, 0].imag * basis[0, s] + h * slopes[lower, 0].imag * basis[1, s]
                      + roots[upper, 0].imag * basis[2, s] + h * slopes[upper, 0].imag * basis[3, s])
                w1 = (roots[lower, 1].imag * basis[0, s] + h * slopes[lower, 1].imag * basis[1, s]
                      + roots[upper, 1].imag * basis[2, s] + h * slopes[upper, 1].imag * basis[3, s])
                ratio = ((w0 - w1) / (w0 + w1)) ** 2
                if not (math.isfinite(ratio) and h > 0.0):
                    ratio = math.inf
                if (side == 0 and s == 0) or ratio < smallest:
                    smallest = ratio
                    speed, start = u0 + (u1 - u0) * samples[s], lower
        return speed, start

    @_jit
    def _follow(fn, tests, sec, start, slopes, speeds, floor, roots, tangents, lost, last_speed, last_roots, folds,
                first):
        # track_roots then closest_separation of one design on its own scratch arrays (reset here).
        roots[:] = complex(math.nan, math.nan)
        tangents[:] = complex(math.nan, math.nan)
        folds[:] = False
        lost[0], lost[1] = False, False
        last_speed[0] = speeds[0]
        last_roots[0], last_roots[1] = start[0], start[1]
        _track(fn, tests, sec, start, slopes, speeds, floor, roots, tangents, lost, last_speed, last_roots, folds)
        return _separation(speeds, roots, lost, last_speed[0], last_roots, folds, first)

    @_jit
    def _rest(fn, sec, p0, speed, start, slopes):
        # harmonic_batch.rest_roots of one design: the still-air roots p0 carried to speed along their tangents.
        for j in range(2):
            _, r_s, r_w, r_u = _determinant(fn, sec, p0[j], speed)
            a, bw, cs, dw = r_s.real, r_w.real, r_s.imag, r_w.imag
            slopes[j] = (-(dw * r_u.real - bw * r_u.imag) + 1j * (cs * r_u.real - a * r_u.imag)) / (a * dw - bw * cs)
            start[j] = p0[j] + speed * slopes[j]

    @_jit
    def _search_all(fn, tests, packed, still_air, rest, grid, floor, first, fine_t, samples, basis, separation):
        # theodorsen_batch._search of every design: the coarse grid, the fine one about its minimum, and the
        # closest approach of the Hermite interpolants about the fine minimum.
        count, points = grid.shape[1], fine_t.size
        roots = np.empty((count, 2), np.complex128)
        tangents = np.empty((count, 2), np.complex128)
        fine_roots = np.empty((points, 2), np.complex128)
        fine_tangents = np.empty((points, 2), np.complex128)
        end_roots = np.empty((2, 2), np.complex128)
        end_tangents = np.empty((2, 2), np.complex128)
        fine = np.empty(points)
        end = np.empty(2)
        lost = np.zeros(2, np.bool_)
        folds = np.zeros(count, np.bool_)
        fine_folds = np.zeros(points, np.bool_)
        end_folds = np.zeros(2, np.bool_)
        last_speed = np.empty(1)
        last_roots = np.empty(2, np.complex128)
        start = np.empty(2, np.complex128)
        slopes = np.empty(2, np.complex128)
        for i in range(packed.shape[0]):
            sec = packed[i]
            _rest(fn, sec, still_air[i], rest[i], start, slopes)
            coarse, best = _follow(fn, tests, sec, start, slopes, grid[i], floor[i], roots, tangents, lost,
                                   last_speed, last_roots, folds, first)
            if math.isfinite(coarse):
                a, b = max(best - 1, first), min(best + 1, count - 1)
                top = min(grid[i, b], last_speed[0])
                for j in range(points):
                    fine[j] = grid[i, a] + (top - grid[i, a]) * fine_t[j]
                refined, fine_best = _follow(fn, tests, sec, roots[a], tangents[a], fine, floor[i], fine_roots,
                                             fine_tangents, lost, last_speed, last_roots, fine_folds, 0)
                if math.isfinite(refined):
                    closest, a = _hermite(fine, fine_roots, fine_tangents, fine_best, 0, samples, basis)
                    end[0], end[1] = fine[a], closest
                    final, _ = _follow(fn, tests, sec, fine_roots[a], fine_tangents[a], end, floor[i], end_roots,
                                       end_tangents, lost, last_speed, last_roots, end_folds, 0)
                    refined = _fmin(refined, final)
                coarse = _fmin(coarse, refined)
            separation[i] = coarse


def _pack(sections: SectionArrays) -> np.ndarray:
    """(N, 27) rows of b, rho, g, then M, K, Q_m, Q_r, Q_cr, Q_cs (each 2 x 2, row-major)."""
    n = sections.size
    matrices = [sections.mass, sections.stiffness, *sections.aero]
    return np.hstack([sections.semichord[:, None], sections.density[:, None], sections.structural_damping[:, None]]
                     + [np.asarray(x, float).reshape(n, 4) for x in matrices])


def _tests() -> np.ndarray:
    """The tests' constants, read from their modules at each call: an argument of the kernel, not compiled
    into it, because numba's cache of this module would not see a change of another module's constant."""
    return np.array([pk_batch.NEWTON_LIMIT, pk_batch.STOP, pk_continuation.CONTRACTION, pk_continuation.CAPTURE,
                     pk_batch.COINCIDENT, pk_fold.CONTRACTION, pk_fold.ARC_LENGTH, pk_fold.MAX_STEP,
                     pk_fold.MAX_STEPS, pk_fold.FIRST_STEP, pk_fold.STEP_FLOOR], float)


_state = {"loaded": False}


def loaded() -> bool:
    """True once the compiled kernel has run in this process (numba started, the machine code loaded)."""
    return _state["loaded"]


def track_roots(sections: SectionArrays, start, slopes, speeds, floor) -> Tracked:
    """:func:`wingflutter.numerics.pk_batch.track_roots`, compiled (module docstring); needs :data:`AVAILABLE`."""
    speeds = np.ascontiguousarray(speeds, float)
    n, count = speeds.shape
    roots = np.full((n, count, 2), complex(np.nan, np.nan))
    tangents = roots.copy()
    lost = np.zeros((n, 2), bool)
    folds = np.zeros((n, count), bool)
    last_speed = speeds[:, 0].copy()
    last_roots = np.array(start, complex, copy=True).reshape(n, 2)
    _track_all(ADDRESSES, _tests(), _pack(sections), np.ascontiguousarray(start, complex),
               np.ascontiguousarray(slopes, complex), speeds, np.ascontiguousarray(floor, float),
               roots, tangents, lost, last_speed, last_roots, folds)
    _state["loaded"] = True
    return Tracked(roots=roots, slopes=tangents, lost=lost, last_speed=last_speed, last_roots=last_roots, folds=folds)


def search(sections: SectionArrays, still_air, rest, grid, first: int, fine_t, floor) -> np.ndarray:
    """The Theodorsen batch's search of the closest separation (``theodorsen_batch._search``), compiled: the
    still-air roots ``still_air`` (N, 2) carried to the speeds ``rest`` (N,)
    (:func:`~wingflutter.numerics.harmonic_batch.rest_roots`), tracked over ``grid`` (N, S) with the smallest
    steps ``floor`` (N,) and their separation taken from column ``first`` on, then over the speeds ``fine_t``
    (fractions of the span between the grid minimum's neighbours), then at the Hermite interpolants' closest
    approach: the separation (N,) [-]. Needs :data:`AVAILABLE`."""
    grid = np.ascontiguousarray(grid, float)
    n = grid.shape[0]
    separation = np.empty(n)
    _search_all(ADDRESSES, _tests(), _pack(sections), np.ascontiguousarray(still_air, complex),
                np.ascontiguousarray(rest, float), grid, np.ascontiguousarray(floor, float), first,
                np.ascontiguousarray(fine_t, float), pk_batch._HERMITE_T, np.ascontiguousarray(pk_batch._HERMITE_BASIS),
                separation)
    _state["loaded"] = True
    return separation


__all__ = ["AVAILABLE", "loaded", "search", "track_roots"]
