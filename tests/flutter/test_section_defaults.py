"""Issue 13, item 6: the defaults of a section's aerodynamics, and the reason of an instability from rest.

A section case without ``[aero]`` (case file, sweep file, ``analyze(section)``) is solved with the
most accurate model, Theodorsen's exact C(k), by p-k: for the Hodges & Pierce section it lands
0.5 % to 1.5 % above the Peters 6-state value U_F / (b omega_alpha) = 2.165 (docs/references.md,
section 1; the band of tests/validation/test_hodges_pierce_unsteady.py). ``model =
"quasi-steady"`` means the paper's reproduced model, with the apparent mass; the bare C(k) = 1
model is unstable from U -> 0+ on this section (its pitch damping -C_La rho U b^3 (1/4 - a^2) is
negative for a = -1/5), and ``solve`` says why in one line.
"""

import numpy as np
import pytest
import scipy.linalg
from click.testing import CliRunner

from hp_case import HP, SEA_LEVEL_DENSITY, SECTION_TOML, case_toml
from tests.validation_registry import validation
from wingflutter import Flow, SpeedGrid, TypicalSection, analyze
from wingflutter.cli.main import cli
from wingflutter.campaign.sweep_def import sweep_from_dict
from wingflutter.core.validate import InputError
from wingflutter.flutter.detection import growth_at_rest
from wingflutter.io.case import case_from_dict, parse_toml
from wingflutter.numerics.eigen_sweep import eigen_sweep

PETERS_SPEED = 2.165
"""U_F / (b omega_alpha) of the Peters 6-state p-method (Hodges & Pierce, references.md sec. 1)."""
B_OMEGA = 50.0
"""b omega_alpha [m/s] of the dimensional section of ``hp_case`` (b = 1 m, omega_alpha = 50 rad/s)."""
GRID = dict(speed_max=130.0, speed_step=1.0)


def _case(aero: str):
    return case_from_dict(parse_toml(case_toml(**GRID, aero=aero), "case.toml"))


def _solve(case):
    return case.method.analyze(case.structure, case.aero, case.flow, case.classifier)


@pytest.fixture(scope="module")
def default_result():
    return _solve(_case(""))


@validation(kind="validation", source="references.md sec. 1: exact Theodorsen lands about 1 % above the Peters value 2.165 "
            "(Hodges & Pierce 2011 ch. 5); a case without [aero] must be that model and method",
            tolerance="U_F / (b omega_alpha) 0.5 % to 1.5 % above 2.165, as tests/validation/test_hodges_pierce_unsteady.py")
def test_a_section_case_without_aero_is_theodorsen_by_pk(default_result):
    assert default_result.model["model"] == "theodorsen" and default_result.model["method"] == "pk"
    assert not default_result.unstable_from_zero
    assert 0.005 < default_result.flutter_speed / B_OMEGA / PETERS_SPEED - 1.0 < 0.015


@validation(kind="validation", source="references.md sec. 1: exact Theodorsen about 1 % above the Peters value 2.165",
            tolerance="the same band; analyze() without aero and method is the case file's default")
def test_analyze_without_aero_is_theodorsen_by_pk():
    section = TypicalSection.from_nondimensional(**HP, semichord=1.0, pitch_frequency=1.0, density=1.0)
    result = analyze(section, flow=Flow(density=1.0, grid=SpeedGrid(speed_max=2.6, speed_step=0.02)))
    assert result.model["model"] == "theodorsen" and result.model["method"] == "pk"
    assert 0.005 < result.reduced_velocity / PETERS_SPEED - 1.0 < 0.015


def test_a_sweep_file_without_aero_has_the_case_default():
    data = parse_toml(SECTION_TOML + '\n[sweep]\n"section.mass_ratio" = [10.0, 20.0]\n', "sweep.toml")
    definition = sweep_from_dict(data)
    # The default method (p-k) of the default model runs on the Theodorsen batch.
    assert definition.model == "theodorsen" and definition.vectorised
    quasi = sweep_from_dict({**data, "aero": {"model": "quasi-steady"}})
    assert quasi.model == "quasi-steady" and quasi.apparent_mass


@validation(kind="validation", source="Hodges & Pierce ch. 5 / theory.md: with C(k) = 1 and no apparent mass the pitch damping "
            "-C_La rho U b^3 (1/4 - a^2) < 0 for a = -1/5 (unstable from U -> 0+); the apparent mass adds pi rho b^3 (1/2 - a)",
            tolerance="exact equality of the two quasi-steady spellings; the bare model's U_F is exactly 0 with the flag")
def test_quasi_steady_means_with_apparent_mass():
    implicit = _solve(_case('[aero]\nmodel = "quasi-steady"\n'))
    explicit = _solve(_case('[aero]\nmodel = "quasi-steady"\napparent_mass = true\n'))
    bare = _solve(_case('[aero]\nmodel = "quasi-steady"\napparent_mass = false\n'))
    assert implicit.model["apparent_mass"] is True
    assert implicit.flutter_speed == explicit.flutter_speed and implicit.divergence_speed == explicit.divergence_speed
    assert implicit.flutter_speed > 0.0 and not implicit.unstable_from_zero
    assert bare.flutter_speed == 0.0 and bare.unstable_from_zero


def _modal_growth(section, aero) -> np.ndarray:
    """-phi^T C_a phi / (2 phi^T M phi) [1/m] of each still-air mode, in ascending frequency (closed form)."""
    form = aero.system(section, SEA_LEVEL_DENSITY).second_order
    _, shapes = scipy.linalg.eigh(form.stiffness, form.mass)
    return np.array([-(phi @ form.damping @ phi) / (2.0 * phi @ form.mass @ phi) for phi in shapes.T])


@validation(kind="validation", source="first-order perturbation of an undamped structure: "
            "d sigma / dU = -phi^T C_a phi / (2 phi^T M phi) (phi from the symmetric K, M eigenproblem)",
            tolerance="1e-9 relative: two eigen decompositions of the same matrices")
def test_growth_at_rest_is_the_modal_aerodynamic_damping():
    from wingflutter.aero.quasi_steady import QuasiSteady

    section = TypicalSection.from_nondimensional(**HP, semichord=1.0, pitch_frequency=50.0, density=SEA_LEVEL_DENSITY)
    for aero in (QuasiSteady(), QuasiSteady(apparent_mass=True)):
        system = aero.system(section, SEA_LEVEL_DENSITY)
        sweep = eigen_sweep(system, np.array([0.0, 1.0]))
        rates = growth_at_rest(system, sweep)[sweep.modes]
        np.testing.assert_allclose(rates, _modal_growth(section, aero), rtol=1e-9)
    # The premise of the one-line reason: without the apparent mass the pitch mode's damping falls.
    assert _modal_growth(section, QuasiSteady())[1] > 0.0 > _modal_growth(section, QuasiSteady(apparent_mass=True))[1]


def test_solve_says_in_one_line_why_the_bare_model_is_unstable_from_zero(tmp_path):
    path = tmp_path / "case.toml"
    path.write_text(case_toml(**GRID, aero='[aero]\nmodel = "quasi-steady"\napparent_mass = false\n'))
    out = CliRunner().invoke(cli, ["solve", str(path)])
    assert out.exit_code == 0, out.output
    reasons = [line for line in out.output.splitlines() if "negative aerodynamic damping" in line]
    assert len(reasons) == 1
    line = reasons[0]
    assert line.startswith("note: unstable from U -> 0+: the quasi-steady model without apparent mass gives mode 2 (pitch)")
    assert line.endswith('use apparent_mass = true or model = "theodorsen"')
    section = TypicalSection.from_nondimensional(**HP, semichord=1.0, pitch_frequency=50.0, density=SEA_LEVEL_DENSITY)
    from wingflutter.aero.quasi_steady import QuasiSteady

    assert f"d sigma/dU = {_modal_growth(section, QuasiSteady())[1]:.3g} 1/m" in line


def test_the_reason_names_only_the_remedies_that_remove_the_instability(tmp_path):
    """Elastic axis aft of mid-chord: the apparent mass leaves the pitch damping negative, -2 pi rho b^3 a (1/2 - a)."""
    aft = SECTION_TOML.replace("elastic_axis = -0.2", "elastic_axis = 0.3")
    for apparent_mass in ("false", "true"):
        case = case_from_dict(parse_toml(aft + '[aero]\nmodel = "quasi-steady"\napparent_mass = ' + apparent_mass + "\n", "c"))
        result = _solve(case)
        assert result.flutter_speed == 0.0 and result.unstable_from_zero
        (reason,) = [n for n in result.notes if "negative aerodynamic damping" in n]
        assert reason.endswith('; use model = "theodorsen"')


def test_the_key_table_states_the_defaults():
    from wingflutter.io.case import AERO_KEYS

    assert '(default "theodorsen")' in AERO_KEYS["model"]
    assert "default true" in AERO_KEYS["apparent_mass"]
    assert '"pk" for theodorsen' in AERO_KEYS["method"]


def test_a_method_the_default_model_cannot_use_is_refused():
    with pytest.raises(InputError, match='does not apply to model = \'theodorsen\''):
        _case('[aero]\nmethod = "p"\n')
