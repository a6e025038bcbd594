"""The hard / soft rule of :mod:`wingflutter.flutter.classify`, the same for every model and method.

The rule reads the closest relative frequency separation of the two participating modes from the
start of the envelope up to the flutter speed. On the Hodges & Pierce section and on Goland every
damped model (quasi-steady, Jones, Peters, Theodorsen by p-k and by k) flutters with the plunge /
bending and pitch / torsion frequencies at least 15 % apart, so it is soft; the steady model has no
aerodynamic damping, so it can only flutter where its two frequencies meet exactly: hard.
"""

from types import SimpleNamespace

import numpy as np
import pytest

from tests.validation_registry import validation
from wingflutter import Classifier, Flow, SpeedGrid, TypicalSection
from wingflutter.aero.finite_state import Jones, Peters
from wingflutter.aero.quasi_steady import QuasiSteady, Steady
from wingflutter.aero.strip import StripJones, StripPeters, StripQuasiSteady, StripSteady, StripTheodorsen
from wingflutter.aero.theodorsen import Theodorsen
from wingflutter.flutter.classify import closest_separation
from wingflutter.flutter.k_method import KMethod
from wingflutter.flutter.p_method import PMethod
from wingflutter.flutter.pk import PK
from wingflutter.flutter.wing_analysis import WingMethod
from wingflutter.geometry import RectangularPlanform
from wingflutter.structure.stiffness import Flexible, PaperMapping
from wingflutter.structure.wing_model import Wing

from hp_case import HP, SEA_LEVEL_DENSITY

DAMPED_SECTION_MODELS = [
    ("quasi-steady", QuasiSteady(), PMethod()),
    ("quasi-steady + apparent mass", QuasiSteady(apparent_mass=True), PMethod()),
    ("jones", Jones(), PMethod()),
    ("peters", Peters(states=6), PMethod()),
    ("theodorsen p-k", Theodorsen(), PK()),
    ("theodorsen k", Theodorsen(), KMethod()),
]
DAMPED_STRIP_MODELS = [
    ("strip quasi-steady", StripQuasiSteady(), PMethod()),
    ("strip quasi-steady + apparent mass", StripQuasiSteady(apparent_mass=True), PMethod()),
    ("strip jones", StripJones(), PK()),
    ("strip peters", StripPeters(states=6), PK()),
    ("strip theodorsen p-k", StripTheodorsen(), PK()),
    ("strip theodorsen k", StripTheodorsen(), KMethod()),
]
# Smallest closest separation of a damped model on these cases (Jones on the section, 0.159)
# over the default tolerance: the soft labels do not hang on the last digits of any model.
SOFT_MARGIN = 1.5

GOLAND_SECTION = dict(semichord=0.9144, mass_per_span=35.71, pitch_inertia=8.64, elastic_axis=-0.34, cg_offset=0.2)
GOLAND_WING = dict(elastic_axis=-0.34, cg_offset=0.2, mass_per_span=35.71, pitch_inertia=8.64,
                   bending_stiffness=9.77e6, torsional_stiffness=0.987e6)


def _hp_section():
    return TypicalSection.from_nondimensional(**HP, semichord=1.0, pitch_frequency=50.0, density=SEA_LEVEL_DENSITY)


def _goland_section():
    """The seed paper's Goland 2-DOF section (its spring mapping, Table 2)."""
    k_h, k_a = Flexible(bending_stiffness=9.77e6, torsional_stiffness=0.987e6, mapping=PaperMapping(), length=6.096).stiffnesses(
        mass_per_span=GOLAND_SECTION["mass_per_span"], pitch_inertia=GOLAND_SECTION["pitch_inertia"])
    return TypicalSection(**GOLAND_SECTION, plunge_stiffness=k_h, pitch_stiffness=k_a)


def _goland_wing():
    return Wing(planform=RectangularPlanform(semi_span=6.096, chord=1.8288), bending_modes=3, torsion_modes=3, **GOLAND_WING)


SECTION_FLOW = Flow(density=SEA_LEVEL_DENSITY, grid=SpeedGrid(speed_max=250.0, speed_step=1.0))
WING_FLOW = Flow(density=SEA_LEVEL_DENSITY, grid=SpeedGrid(speed_min=2.0, speed_max=250.0, speed_step=2.0))


def _check_rule(result, tolerance):
    """The label is the rule applied to the reported inputs, and the inputs are in the JSON."""
    inputs = result.mechanism_inputs
    assert inputs.tolerance == tolerance
    assert result.mechanism == ("hard" if inputs.closest_separation <= tolerance else "soft")
    speeds = result.sweep.speeds
    last = speeds[min(np.searchsorted(speeds, result.flutter_speed), speeds.size - 1)]
    assert inputs.at_speed <= last
    assert result.to_dict()["mechanism_inputs"] == {
        "modes": list(inputs.modes), "closest_separation": inputs.closest_separation,
        "at_speed": inputs.at_speed, "tolerance": tolerance,
    }


@validation(kind="property", source="issue 11 item 5: one mechanism rule for every aerodynamic model and method (Hodges & Pierce section)",
            tolerance="exact labels; every damped model's closest separation at least 1.5 x the tolerance")
@pytest.mark.parametrize("name, aero, method", DAMPED_SECTION_MODELS, ids=[m[0] for m in DAMPED_SECTION_MODELS])
def test_hodges_pierce_damped_models_are_soft(name, aero, method):
    classifier = Classifier()
    result = method.analyze(_hp_section(), aero, SECTION_FLOW, classifier)
    _check_rule(result, classifier.coalescence_tolerance)
    assert result.mechanism == "soft"
    assert result.mechanism_inputs.modes == ("mode 1 (plunge)", "mode 2 (pitch)")
    assert result.mechanism_inputs.closest_separation > SOFT_MARGIN * classifier.coalescence_tolerance


@validation(kind="property", source="issue 11 item 5: one mechanism rule for every aerodynamic model and method (Goland section and 3 + 3 mode wing)",
            tolerance="exact labels; every damped model's closest separation at least 1.5 x the tolerance")
@pytest.mark.parametrize("name, aero, method", DAMPED_SECTION_MODELS + DAMPED_STRIP_MODELS,
                         ids=[m[0] for m in DAMPED_SECTION_MODELS + DAMPED_STRIP_MODELS])
def test_goland_damped_models_are_soft(name, aero, method):
    classifier = Classifier()
    if name.startswith("strip"):
        result = WingMethod(method=method).analyze(_goland_wing(), aero, WING_FLOW, classifier)
    else:
        result = method.analyze(_goland_section(), aero, SECTION_FLOW, classifier)
    _check_rule(result, classifier.coalescence_tolerance)
    assert result.mechanism == "soft"
    assert result.mechanism_inputs.closest_separation > SOFT_MARGIN * classifier.coalescence_tolerance


@validation(kind="property", source="steady aerodynamics is undamped: flutter is the exact coalescence of two frequencies (discriminant of det(K(U) + z M) = 0)",
            tolerance="separation below 1e-12 (round-off of two equal frequencies) on any grid step")
@pytest.mark.parametrize("case", ["hodges-pierce section", "goland section", "goland wing"])
@pytest.mark.parametrize("step", [0.5, 5.0])
def test_steady_flutter_is_hard_on_any_grid(case, step):
    classifier = Classifier()
    grid = SpeedGrid(speed_min=2.0, speed_max=250.0, speed_step=step)
    flow = Flow(density=SEA_LEVEL_DENSITY, grid=grid)
    if case == "goland wing":
        result = WingMethod(method=PMethod()).analyze(_goland_wing(), StripSteady(), flow, classifier)
    else:
        structure = _hp_section() if case == "hodges-pierce section" else _goland_section()
        result = PMethod().analyze(structure, Steady(), flow, classifier)
    _check_rule(result, classifier.coalescence_tolerance)
    assert result.mechanism == "hard"
    assert result.mechanism_inputs.closest_separation < 1e-12


def test_tolerance_decides_between_the_same_inputs():
    """A looser tolerance turns the same inputs hard; the inputs do not depend on it."""
    strict, loose = Classifier(), Classifier(coalescence_tolerance=0.3)
    a = PMethod().analyze(_hp_section(), Jones(), SECTION_FLOW, strict)
    b = PMethod().analyze(_hp_section(), Jones(), SECTION_FLOW, loose)
    assert (a.mechanism, b.mechanism) == ("soft", "hard")
    assert a.mechanism_inputs.closest_separation == b.mechanism_inputs.closest_separation
    assert b.mechanism_inputs.tolerance == 0.3


def test_no_flutter_has_no_inputs():
    """Without flutter the label is none and only the tolerance is reported."""
    flow = Flow(density=SEA_LEVEL_DENSITY, grid=SpeedGrid(speed_max=50.0, speed_step=1.0))
    result = PK().analyze(_hp_section(), Theodorsen(), flow, Classifier())
    assert result.mechanism == "none"
    assert result.to_dict()["mechanism_inputs"] == {"modes": None, "closest_separation": None, "at_speed": None, "tolerance": 0.1}


def _sweep(speeds, *frequencies):
    names = tuple(f"mode {i + 1}" for i in range(len(frequencies)))
    return SimpleNamespace(speeds=np.asarray(speeds, float), frequency=np.column_stack(frequencies), mode_names=names)


def test_rule_on_hand_made_frequencies():
    """Hand-computed minima: only rows up to the step holding U_F count, NaN rows are skipped."""
    speeds = [0.0, 1.0, 2.0, 3.0, 4.0]
    f1 = np.array([1.0, 1.0, np.nan, 1.0, 1.0])
    f2 = np.array([3.0, 2.0, 1.0, 1.5, 1.0])
    sweep = _sweep(speeds, f1, f2)
    # U_F = 2.5: rows 0-3 count; row 2 is NaN, so the minimum is |1 - 1.5| / 1.25 = 0.4 at U = 3.
    found = closest_separation(sweep, 2.5, "mode 2", 0.1)
    assert found.closest_separation == pytest.approx(0.4, rel=1e-15)
    assert found.at_speed == 3.0 and found.modes == ("mode 1", "mode 2")
    # U_F exactly on a grid speed: that row is the last one.
    assert closest_separation(sweep, 1.0, "mode 2", 0.1).closest_separation == pytest.approx(2.0 / 3.0, rel=1e-15)


def test_rule_pairs_the_flutter_mode_or_every_mode():
    """The flutter branch's nearest partner; a flutter branch outside the reported modes lets every pair take part."""
    speeds = [0.0, 1.0]
    sweep = _sweep(speeds, [1.0, 1.0], [2.0, 2.0], [2.1, 2.1])
    assert closest_separation(sweep, 1.0, "mode 1", 0.1).modes == ("mode 1", "mode 2")
    lag = closest_separation(sweep, 1.0, "lag state", 0.1)
    assert lag.modes == ("mode 2", "mode 3") and lag.closest_separation == pytest.approx(0.1 / 2.05, rel=1e-14)


def test_rule_ignores_non_oscillatory_branches():
    """A real root (omega = 0) or a missing branch has no frequency to coalesce: no inputs, soft."""
    sweep = _sweep([0.0, 1.0], [0.0, 0.0], [2.0, 2.0])
    found = closest_separation(sweep, 1.0, "mode 2", 0.1)
    assert found.closest_separation is None and found.modes is None
    assert Classifier().classify(True, found.closest_separation) == "soft"
