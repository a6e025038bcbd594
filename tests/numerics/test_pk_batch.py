"""The batched p-k root tracking's pieces (numerics.pk_batch, issue 16 item 1), against closed forms."""

from __future__ import annotations

import math

import numpy as np

from wingflutter.campaign.theodorsen_batch import PROBE, section_arrays
from wingflutter.flutter.pk import ZERO_SPEED
from wingflutter.numerics import harmonic_batch
from wingflutter.numerics.pk_batch import HERMITE_SAMPLES, Tracked, hermite_minimum, step_floor, track_roots


def tracked_frequencies(speeds, omega, slope) -> Tracked:
    """A Tracked of one design whose two branch frequencies and their tangents are given on ``speeds``."""
    roots = (-1.0 + 1j * omega)[None]
    slopes = (0.0 + 1j * slope)[None]
    return Tracked(roots=roots, slopes=slopes, lost=np.zeros((1, 2), bool), last_speed=speeds[:, -1],
                   last_roots=roots[:, -1], folds=np.zeros(roots.shape[:2], bool))


def test_hermite_minimum_finds_the_closest_approach_of_cubic_frequencies():
    """Frequencies 10 +- d/2 with d = 1 + (U - U*)^2: the cubic Hermite interpolants are exact, the closest
    approach is at U*, placed on a sample of the step above the grid column."""
    speeds = np.array([[0.0, 1.0, 2.0, 3.0]])
    target = 1.0 + 2.0 / HERMITE_SAMPLES
    u = speeds[0]
    d, dd = 1.0 + (u - target) ** 2, 2.0 * (u - target)
    omega = np.stack([10.0 + 0.5 * d, 10.0 - 0.5 * d], axis=1)
    slope = np.stack([0.5 * dd, -0.5 * dd], axis=1)
    speed, start = hermite_minimum(speeds, tracked_frequencies(speeds, omega, slope), np.array([0]), np.array([1]), 0)
    assert speed[0] == target and start[0] == 1
    # Below the first column searched the interpolants are not used: the step from column 1 alone.
    speed, start = hermite_minimum(speeds, tracked_frequencies(speeds, omega, slope), np.array([0]), np.array([1]), 1)
    assert speed[0] == target and start[0] == 1


def test_a_step_between_equal_grid_speeds_is_followed_by_the_grid_step():
    """Two equal grid speeds (a step of zero length) do not stall the continuation: the roots reach the last speed,
    those at the repeated speed equal within the Newton stop's error (2^-20 |p|, the root corrected again)."""
    arrays = section_arrays(**PROBE, structural_damping=0.0, lift_slope=2.0 * math.pi)
    onset = harmonic_batch.harmonic_flutter(arrays, 0.0, 100.0)
    rest = np.array([ZERO_SPEED * 100.0])
    start, slopes = harmonic_batch.rest_roots(arrays, onset.still_air, rest)
    tracked = track_roots(arrays, start, slopes, np.array([[rest[0], 20.0, 20.0, 40.0]]), step_floor(np.array([40.0])))
    assert np.isfinite(tracked.roots).all() and not tracked.lost.any()
    np.testing.assert_allclose(tracked.roots[0, 1], tracked.roots[0, 2], rtol=4e-6)


def test_hermite_minimum_at_the_last_column_continues_from_the_step_below_it():
    """At the grid's last column the step above has zero length: its samples are the column itself up to the
    basis's round-off, so they are left out and the roots are continued from the column below (regression:
    the frequencies of a benchmark design whose fine minimum is at its last speed)."""
    speeds = np.array([[83.28601525, 83.36766821, 83.44932116, 83.53097412, 83.61262708]])
    omega = np.array([[22.67023396, 29.46262808], [22.69082722, 29.06112966], [22.71096216, 28.64830599],
                      [22.73063525, 28.21714722], [22.74984269, 27.75688784]])
    slope = np.array([[0.25486677, -4.87220422], [0.24940977, -4.98242873], [0.24377398, -5.15287803],
                      [0.23809118, -5.43176865], [0.23236689, -5.87769012]])
    tracked = tracked_frequencies(speeds, omega, slope)
    speed, start = hermite_minimum(speeds, tracked, np.array([0]), np.array([4]), 0)
    assert speed[0] == speeds[0, 4] and start[0] == 3
    # A grid of equal speeds has only steps of zero length: the first sample, the column below.
    flat = np.full((1, 5), 50.0)
    speed, start = hermite_minimum(flat, tracked, np.array([0]), np.array([2]), 0)
    assert speed[0] == 50.0 and start[0] == 1
