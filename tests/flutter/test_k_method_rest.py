"""The k method decides "unstable from U -> 0+" by the p-k rule on the roots at rest (edge case).

Its V-g curves start at its highest reduced frequency, not at rest, and it used to call a section
unstable from zero only when every branch had g > 0 at its first speed. A section with its elastic
axis at 65 % chord and a lift slope of 1.5 x 2 pi has a pitch mode that grows from rest
(d sigma / dU > 0 at U -> 0+; g > 0 on the k method's own first points too), yet the k method
reported a flutter speed of 61.48 m/s where p-k reported U_F = 0.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from validation_registry import validation
from wingflutter import PK, TypicalSection
from wingflutter.aero.theodorsen import Theodorsen
from wingflutter.flutter.analysis import analyze
from wingflutter.flutter.k_method import KMethod

SECTION = TypicalSection.from_nondimensional(mass_ratio=20.0, frequency_ratio=0.4, radius_of_gyration_squared=0.24,
                                             elastic_axis=0.3, cg_offset=0.1, semichord=1.0, pitch_frequency=50.0,
                                             density=1.225)
AERO = Theodorsen(lift_slope=1.5 * 2.0 * math.pi)


@validation(kind="edge case", source="p-k roots at rest: d sigma/dU at U -> 0+ of the still-air pitch mode is positive; the k method's V-g g > 0 from its first speed",
            tolerance="exact agreement of the two methods' verdict and still-air frequency")
def test_k_method_and_pk_agree_that_the_section_grows_from_rest():
    pk = analyze(SECTION, aero=AERO, method=PK())
    k = analyze(SECTION, aero=AERO, method=KMethod())
    for result in (pk, k):
        assert result.unstable_from_zero and result.flutter_speed == 0.0
        assert result.flutter_mode == "mode 2 (pitch)"
    assert k.flutter_frequency == pytest.approx(pk.flutter_frequency, rel=1e-12)
    # The k method's own V-g data agree: the pitch branch has g > 0 at its lowest speeds.
    pitch = k.sweep.mode_names.index("mode 2 (pitch)")
    assert np.all(k.sweep.damping_g[1:6, pitch] > 0.0)
