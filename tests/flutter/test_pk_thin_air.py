"""p-k in thin air: a crossing flagged where sigma itself has not changed sign (edge case, regression of a crash).

At rho = rho_0 / 10,000 the Goland wing's bending branch is weakly unstable over a grid step
before the sweep flags it: sigma > 0 there but below the round-off threshold of
``is_unstable``, so the flagged step held no sign change and Brent raised ``ValueError`` (a
traceback from ``wingflutter solve``). The refinement now brackets the sign change of sigma
nearest the flagged step; the flutter point is then the k method's (Theodorsen) and the exact
Kronecker-sum boundary's (Jones), independent solutions of the same equations.
"""

from __future__ import annotations

import pytest

from validation_registry import validation
from wingflutter import Flow, SpeedGrid
from wingflutter.aero.strip import StripJones, StripTheodorsen
from wingflutter.flutter.k_method import KMethod
from wingflutter.flutter.p_method import PMethod
from wingflutter.flutter.pk import PK
from wingflutter.flutter.wing_analysis import analyze_wing
from wingflutter.io.case import load_case

GOLAND = load_case("examples/goland.toml").structure
THIN = 1.225e-4


@validation(kind="edge case", source="k method on the same harmonic flutter equation (Hassig 1971): p-k and k meet at g = 0",
            tolerance="1e-8 relative (p-k converges k to 1e-9)")
def test_thin_air_theodorsen_pk_equals_the_k_method():
    flow = Flow(density=THIN, grid=SpeedGrid(speed_min=100.0, speed_max=25000.0, speed_step=100.0))
    pk = analyze_wing(GOLAND, aero=StripTheodorsen(), method=PK(), flow=flow).result
    k = analyze_wing(GOLAND, aero=StripTheodorsen(), method=KMethod(), flow=flow).result
    assert pk.flutter_mode == k.flutter_mode == "mode 1 (bending 1)"
    assert pk.flutter_speed == pytest.approx(k.flutter_speed, rel=1e-8)
    assert pk.flutter_frequency == pytest.approx(k.flutter_frequency, rel=1e-8)


@validation(kind="edge case", source="Kronecker-sum (bialternate) flutter boundary of the Jones strip model's state space",
            tolerance="1e-8 relative (p-k tolerance 1e-9 on k)")
def test_thin_air_jones_pk_equals_the_exact_boundary():
    flow = Flow.at(density=THIN, speeds=SpeedGrid(speed_min=1.0, speed_max=250.0, speed_step=1.0), speed_kind="eas")
    pk = analyze_wing(GOLAND, aero=StripJones(), method=PK(), flow=flow).result
    exact = analyze_wing(GOLAND, aero=StripJones(), method=PMethod(), flow=flow).result.exact_flutter_speed
    assert pk.flutter_speed == pytest.approx(exact, rel=1e-8)
