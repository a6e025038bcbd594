"""Batched exact flutter of Theodorsen sections (issue 16, item 1, first bullet).

:func:`wingflutter.campaign.theodorsen_batch.solve_theodorsen_batch` against the per-design p-k
method (and the k method) on random designs of the sweep examples' ranges, on the Hodges & Pierce
section's published band, and on the edge cases the p-k method decides by its own rules: a hump
mode, a hump narrower than the batch's lattice step, an instability from U -> 0+, an envelope that
starts above zero. The per-design methods are independent of the batch: p-k continues its roots
in U and solves the flutter equation by bordered Newton in (U, k); the k method tracks V-g
branches by eigenvalue continuation in k and refines them by Brent's method.
"""

import math

import numpy as np
import pytest

from hp_case import HP, SEA_LEVEL_DENSITY
from tests.validation_registry import validation
from wingflutter import Flow, SpeedGrid, TypicalSection
from wingflutter.aero.theodorsen import Theodorsen
from wingflutter.aero.theodorsen_function import theodorsen, theodorsen_derivative
from wingflutter.campaign import status
from wingflutter.campaign.batch import MECHANISMS
from wingflutter.campaign.theodorsen_batch import section_arrays, solve_theodorsen_batch
from wingflutter.core.tolerances import DEFAULT_TOLERANCES
from wingflutter.flutter.analysis import analyze
from wingflutter.flutter.detection import growing_at_rest
from wingflutter.flutter.k_method import KMethod
from wingflutter.flutter.pk import PK
from wingflutter.numerics import harmonic_batch

RHO = SEA_LEVEL_DENSITY
B, OMEGA_ALPHA, SPEED_MAX = 1.0, 50.0, 250.0
# The p-k and k methods converge their flutter points to about 1e-12; 1e-8 is the bar.
REL = 1e-8
DESIGNS = 200
# Every K_METHOD_EVERY-th random design is also solved by the k method (0.25 s a design).
K_METHOD_EVERY = 16


def random_designs(n: int, seed: int = 16) -> list[dict]:
    """Nondimensional designs in the sweep examples' ranges (derandomised), mass matrix positive definite."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        d = dict(mass_ratio=float(np.exp(rng.uniform(math.log(5.0), math.log(100.0)))),
                 radius_of_gyration_squared=rng.uniform(0.1, 0.6), elastic_axis=rng.uniform(-0.6, 0.2),
                 cg_offset=rng.uniform(0.0, 0.4), frequency_ratio=rng.uniform(0.2, 1.5),
                 structural_damping=rng.uniform(0.0, 0.03))
        if d["radius_of_gyration_squared"] > 1.05 * d["cg_offset"] ** 2:
            out.append(d)
    return out


def sections(designs: list[dict]) -> list[TypicalSection]:
    return [TypicalSection.from_nondimensional(**d, semichord=B, pitch_frequency=OMEGA_ALPHA, density=RHO) for d in designs]


def batch(secs: list[TypicalSection], *, lift_slope=2.0 * math.pi, speed_min=0.0, speed_max=SPEED_MAX):
    def field(name):
        return np.array([getattr(s, name) for s in secs])

    return solve_theodorsen_batch(
        semichord=field("semichord"), mass_per_span=field("mass_per_span"), pitch_inertia=field("pitch_inertia"),
        elastic_axis=field("elastic_axis"), cg_offset=field("cg_offset"), plunge_stiffness=field("plunge_stiffness"),
        pitch_stiffness=field("pitch_stiffness"), structural_damping=field("structural_damping"), density=RHO,
        lift_slope=lift_slope, speed_min=speed_min, speed_max=speed_max)


def flow(speed_min=0.0, speed_max=SPEED_MAX, step=1.0) -> Flow:
    return Flow(density=RHO, grid=SpeedGrid(speed_min=speed_min, speed_max=speed_max, speed_step=step))


def as_float(value) -> float:
    return math.nan if value is None else float(value)


# The batch's separations are those of its own speeds (numerics.pk_batch), the per-design
# ones of a 1 m/s grid: each lies within one grid step's change of the separation of the true
# minimum. The per-design band is that change at its grid minimum (largest difference to a
# neighbouring grid speed); the batch's speeds about its minimum are about as fine, so the two
# differ by at most twice the band, plus SEPARATION_FLOOR for the error of a flat minimum (the
# batch's Newton stops at 2^-10 relative, its frequencies are then good to ~1e-6).
SEPARATION_FLOOR = 1e-5


def per_design_separation(result) -> tuple[float, float]:
    """(closest separation, band) of a per-design p-k result (the rule of wingflutter.flutter.classify)."""
    sweep = result.sweep
    last = min(int(np.searchsorted(sweep.speeds, result.flutter_speed, side="left")), sweep.speeds.size - 1)
    f = sweep.frequency[: last + 1]
    rel = np.abs(f[:, 0] - f[:, 1]) / (0.5 * (f[:, 0] + f[:, 1]))
    k = int(np.argmin(rel))
    assert rel[k] == pytest.approx(result.mechanism_inputs.closest_separation, rel=1e-12)
    neighbours = rel[max(k - 1, 0):k + 2]
    return float(rel[k]), float(np.max(np.abs(neighbours - rel[k])))


def assert_mechanism_equals_per_design(out, i, result, tolerance=0.1) -> bool:
    """The batch's mechanism of design i against the per-design p-k ``result``; False if the batch left it undecided."""
    if result.flutter_speed is None:
        assert MECHANISMS[out.mechanism[i]] == "none" and np.isnan(out.closest_separation[i])
        return True
    if out.mechanism_ambiguous[i]:
        return False
    separation, band = per_design_separation(result)
    margin = 2.0 * band + SEPARATION_FLOOR
    assert abs(out.closest_separation[i] - separation) <= margin, (i, out.closest_separation[i], separation, band)
    if abs(separation - tolerance) > margin:
        assert MECHANISMS[out.mechanism[i]] == result.mechanism, i
    return True


@pytest.fixture(scope="module")
def random_case():
    secs = sections(random_designs(DESIGNS))
    pk = [analyze(s, aero=Theodorsen(), method=PK(), flow=flow()) for s in secs]
    k = {i: analyze(secs[i], aero=Theodorsen(), method=KMethod(), flow=flow())
         for i in range(DESIGNS) if i % K_METHOD_EVERY == 0 or not pk[i].model["converged"]}
    return secs, pk, k, batch(secs)


@validation(kind="property", source="the per-design p-k method (Hassig 1971): the same harmonic flutter equation at "
            "sigma = 0, solved by bordered Newton from its own continuation in U",
            tolerance="1e-8 relative in U_F and omega_F (both converge to about 1e-12); equal no-flutter and "
                      "unstable-from-zero counts")
def test_random_designs_equal_per_design_pk(random_case):
    secs, pk, _, out = random_case
    trusted = np.array([r.model["converged"] for r in pk])
    # A p-k sweep that loses a mode withholds its speed; the k method decides those designs below.
    assert trusted.sum() >= 0.95 * DESIGNS
    ref_speed = np.array([as_float(r.flutter_speed) for r in pk])[trusted]
    ref_omega = np.array([as_float(r.flutter_frequency) for r in pk])[trusted]
    speed, omega = out.flutter_speed[trusted], out.flutter_frequency[trusted]
    assert np.array_equal(np.isnan(speed), np.isnan(ref_speed))
    flutters = ~np.isnan(ref_speed)
    assert 0.5 * DESIGNS < flutters.sum() < trusted.sum()
    np.testing.assert_allclose(speed[flutters], ref_speed[flutters], rtol=REL)
    np.testing.assert_allclose(omega[flutters], ref_omega[flutters], rtol=REL)
    np.testing.assert_allclose(out.reduced_frequency[trusted][flutters], ref_omega[flutters] * B / ref_speed[flutters],
                               rtol=REL)
    assert np.array_equal(out.unstable_from_zero[trusted], np.array([r.unstable_from_zero for r in pk])[trusted])
    names = status.status_names(out.status[trusted])
    no_flutter = np.isin(names, (status.NO_FLUTTER, status.DIVERGENCE_FIRST)) & np.isnan(speed)
    assert no_flutter.sum() == np.isnan(ref_speed).sum()
    assert not np.any(names == status.NOT_CONVERGED)


@validation(kind="property", source="the per-design p-k method's hard / soft rule (flutter.classify) on its own tracked "
            "sweep (1 m/s grid): the closest relative separation of the two branch frequencies up to U_F",
            tolerance="the separation within twice the per-design grid's resolution of it plus 1e-5; the label equal "
                      "except within that margin of the tolerance; no design left to the per-design classifier")
def test_random_designs_mechanism_equals_per_design_pk(random_case):
    _, pk, _, out = random_case
    decided = [assert_mechanism_equals_per_design(out, i, r) for i, r in enumerate(pk) if r.model["converged"]]
    flutters = [i for i, r in enumerate(pk) if r.model["converged"] and r.flutter_speed is not None]
    labels = {MECHANISMS[out.mechanism[i]] for i in flutters}
    assert labels == {"hard", "soft"}
    assert all(decided) and not out.mechanism_ambiguous.any()


# Sections of benchmarks/bench_theodorsen_batch.py (designs 164, 197, 251 and 487 of its first 10,000, seed 2026)
# whose heavily damped p-k root ceases to exist below U_F: at a fold of the p-k fixed point (design 487: the
# root's curve in U turns back, an S, near 96.56 m/s), where the per-design continuation ends the mode and
# continues it aperiodic. The batch once left their mechanism to the per-design classifier.
FOLD_DESIGNS = (
    dict(mass_per_span=57.47815000625009, pitch_inertia=5.936055472951641, elastic_axis=-0.289759916815994,
         cg_offset=0.3052960532611298, plunge_stiffness=186571.03015608928, pitch_stiffness=14840.138682379102,
         structural_damping=0.0030599069362574837),
    dict(mass_per_span=32.78896245776, pitch_inertia=3.9493479076565845, elastic_axis=0.04616936036388719,
         cg_offset=0.3276677778543736, plunge_stiffness=25244.03276202006, pitch_stiffness=9873.369769141462,
         structural_damping=0.02111698297568986),
    dict(mass_per_span=31.283849305250325, pitch_inertia=3.2175255037068338, elastic_axis=0.01994514289003224,
         cg_offset=0.29006377037166453, plunge_stiffness=40763.4288660144, pitch_stiffness=8043.813759267085,
         structural_damping=0.0001496007377487396),
    dict(mass_per_span=85.18094331374652, pitch_inertia=19.825375982383648, elastic_axis=-0.18132564661937017,
         cg_offset=0.31068262372340305, plunge_stiffness=41088.716768587066, pitch_stiffness=49563.43995595912,
         structural_damping=0.02161674059744739),
)


def continuation_separation(section, result) -> tuple[float, float]:
    """(closest separation, band) of the per-design p-k roots up to U_F on the 1 m/s grid and at the p-k
    continuation's own accepted steps (numerics.pk_continuation), which end within its smallest step of the
    speed where a root ceases to exist; over the speeds where both branches oscillate, the band the largest
    change of the separation to a neighbouring such speed."""
    from wingflutter.flutter.pk import ZERO_SPEED, still_air_modes
    from wingflutter.numerics import pk_continuation
    from wingflutter.numerics.pk_equation import PKEquation

    fd = Theodorsen().frequency_domain(section, RHO)
    lam0, shapes0, _ = still_air_modes(fd)
    method = PK()
    steps, _ = pk_continuation._continuation(PKEquation(fd), result.sweep.speeds, lam0, shapes0,
                                             ZERO_SPEED * SPEED_MAX, method.tolerance, method.max_iterations)
    grid = result.sweep.speeds <= result.flutter_speed
    speeds = np.concatenate([result.sweep.speeds[grid], [s.speed for s in steps if s.speed <= result.flutter_speed]])
    both = [s.state == pk_continuation.OSCILLATORY for s in steps if s.speed <= result.flutter_speed]
    f = np.concatenate([np.where(result.sweep.aperiodic_points[grid], np.nan, result.sweep.frequency[grid][:, :2]),
                        [np.where(b, s.p.imag, np.nan) for s, b in zip(steps, both)]])
    order = np.argsort(speeds, kind="stable")
    f = f[order][np.isfinite(f[order]).all(axis=1)]
    rel = np.abs(f[:, 0] - f[:, 1]) / (0.5 * (f[:, 0] + f[:, 1]))
    k = int(np.argmin(rel))
    return float(rel[k]), float(np.max(np.abs(rel[max(k - 1, 0):k + 2] - rel[k])))


@validation(kind="edge case", source="the per-design p-k continuation (numerics.pk_continuation), which ends a root "
            "at a fold of the p-k fixed point and continues it aperiodic: the hard / soft rule's separation on its "
            "1 m/s grid and its own steps, which end within 2^-20 of the envelope of the fold",
            tolerance="twice the change of that separation to a neighbouring speed plus 1e-5; the label equal to "
                      "the per-design one outside that margin of the tolerance; decided in the batch")
def test_designs_whose_root_ceases_to_exist_are_decided_in_the_batch():
    secs = [TypicalSection(semichord=B, **d) for d in FOLD_DESIGNS]
    out = batch(secs)
    assert not out.mechanism_ambiguous.any()
    for i, section in enumerate(secs):
        result = analyze(section, aero=Theodorsen(), method=PK(), flow=flow())
        assert result.flutter_speed is not None and result.sweep.aperiodic_points.any()
        separation, band = continuation_separation(section, result)
        margin = 2.0 * band + SEPARATION_FLOOR
        assert abs(out.closest_separation[i] - separation) <= margin, (i, out.closest_separation[i], separation, band)
        if abs(separation - 0.1) > margin:
            assert MECHANISMS[out.mechanism[i]] == result.mechanism, i


@validation(kind="property", source="the per-design k method (V-g, Theodorsen & Garrick 1940): the flutter point is "
            "g = 0 of its branch, tracked by eigenvalue continuation in k and refined by Brent",
            tolerance="1e-8 relative in U_F and omega_F, on every 16th random design and on each design whose "
                      "p-k sweep withheld its speed")
def test_random_designs_equal_per_design_k_method(random_case):
    _, _, k, out = random_case
    assert len(k) >= DESIGNS // K_METHOD_EVERY
    for i, result in k.items():
        assert not result.unstable_from_zero
        if result.flutter_speed is None:
            assert math.isnan(out.flutter_speed[i]), i
            continue
        assert out.flutter_speed[i] == pytest.approx(result.flutter_speed, rel=REL), i
        assert out.flutter_frequency[i] == pytest.approx(result.flutter_frequency, rel=REL), i


@validation(kind="validation", source="references.md sec. 1 (Hodges & Pierce 2011 ch. 5): exact Theodorsen lands about "
            "1 % above the Peters 6-state U_F / (b omega_alpha) = 2.165; omega_F / omega_alpha = 0.6545; "
            "U_D / (b omega_alpha) = sqrt(8) (closed form)",
            tolerance="U_F 0.5 % to 1.5 % above 2.165 and omega_F within 1.5 %, as "
                      "tests/validation/test_hodges_pierce_unsteady.py; U_D to 1e-12; p-k to 1e-8")
def test_hodges_pierce_section():
    section = TypicalSection.from_nondimensional(**HP, semichord=B, pitch_frequency=OMEGA_ALPHA, density=RHO)
    out = batch([section])
    b_omega = B * OMEGA_ALPHA
    assert 0.005 < out.flutter_speed[0] / b_omega / 2.165 - 1.0 < 0.015
    assert out.flutter_frequency[0] / OMEGA_ALPHA == pytest.approx(0.6545, rel=0.015)
    assert out.divergence_speed[0] / b_omega == pytest.approx(math.sqrt(8.0), rel=1e-12)
    assert status.status_names(out.status)[0] == status.FLUTTER
    pk = analyze(section, aero=Theodorsen(), method=PK(), flow=flow())
    assert out.flutter_speed[0] == pytest.approx(pk.flutter_speed, rel=REL)


# A section with the elastic axis aft (a = 0.3) and a lift slope 1.5 x 2 pi (Prandtl-Glauert at
# M = 0.75): its circulatory pitch damping is negative at rest, so it grows from U -> 0+ without
# structural damping and flutters at low speed, restabilises and flutters again with it.
AFT = {**HP, "elastic_axis": 0.3}
AFT_LIFT_SLOPE = 1.5 * 2.0 * math.pi


@validation(kind="edge case", source="the per-design p-k method's own rules: a hump mode (first onset counts), an "
            "instability from U -> 0+ (growing_at_rest of its roots at rest, U_F = 0 at the root's frequency), "
            "an envelope from speed_min > 0 (its first onset above it), an onset below the batch's first window "
            "(found by extending it)",
            tolerance="1e-8 relative in U_F and omega_F; the same unstable-from-zero flag")
@pytest.mark.parametrize("damping, speed_min, shape", [(1e-3, 0.0, "hump"), (1e-7, 0.0, "from zero"), (1e-3, 10.0, "later"),
                                                      (5e-6, 0.0, "below the window")])
def test_edge_cases_equal_per_design_pk(damping, speed_min, shape):
    section = sections([{**AFT, "structural_damping": damping}])[0]
    pk = analyze(section, aero=Theodorsen(lift_slope=AFT_LIFT_SLOPE), method=PK(), flow=flow(speed_min, 150.0, 0.5))
    out = batch([section], lift_slope=AFT_LIFT_SLOPE, speed_min=speed_min, speed_max=150.0)
    # The premises, from the p-k result alone.
    assert pk.unstable_from_zero == (shape == "from zero")
    if shape == "hump":
        assert pk.humps and pk.flutter_speed < pk.humps[0][1]
    if shape == "later":
        assert any(c.direction < 0 and c.speed > speed_min for c in pk.crossings)
    if shape == "below the window":
        assert 0.0 < pk.flutter_speed < harmonic_batch.LOW_SPEED * 150.0 / harmonic_batch.K_HIGH
    assert bool(out.unstable_from_zero[0]) == pk.unstable_from_zero
    assert out.flutter_speed[0] == pytest.approx(pk.flutter_speed, rel=REL, abs=0.0)
    assert out.flutter_frequency[0] == pytest.approx(pk.flutter_frequency, rel=REL)
    expected = status.UNSTABLE_FROM_ZERO if shape == "from zero" else status.FLUTTER
    assert status.status_names(out.status)[0] == expected
    assert assert_mechanism_equals_per_design(out, 0, pk)


@validation(kind="edge case", source="the per-design p-k method on a 0.1 m/s grid: a flutter hump from 169.8 to "
            "178.4 m/s, narrower than one step of the batch's lattice (33 % in k)",
            tolerance="1e-8 relative in U_F: the hump is found from the dip of |R| it leaves on the lattice")
def test_hump_narrower_than_the_lattice_step():
    design = dict(mass_ratio=65.37258, radius_of_gyration_squared=0.12355, elastic_axis=0.07659, cg_offset=0.10651,
                  frequency_ratio=0.97317, structural_damping=0.02287)
    section = sections([design])[0]
    pk = analyze(section, aero=Theodorsen(), method=PK(), flow=flow(step=0.1))
    onset, restabilised = pk.humps[0][:2]
    step = 10.0 ** (1.0 / harmonic_batch.POINTS_PER_DECADE)
    assert restabilised / onset < step
    out = batch([section])
    assert out.flutter_speed[0] == pytest.approx(pk.flutter_speed, rel=REL)


@validation(kind="edge case", source="the status vocabulary (campaign.status): a design the batch cannot decide is "
            "'not converged', never given a guessed speed",
            tolerance="exact: NaN speeds and the status code, with one Newton step allowed")
def test_undecided_designs_are_not_converged(monkeypatch):
    secs = sections(random_designs(8, seed=3))
    solved = batch(secs)
    monkeypatch.setattr(harmonic_batch, "NEWTON_LIMIT", 1)
    out = batch(secs)
    assert np.all(np.isnan(out.flutter_speed))
    flutters = status.status_names(solved.status) == status.FLUTTER
    assert flutters.sum() >= 4
    assert np.all(status.status_names(out.status)[flutters] == status.NOT_CONVERGED)


@validation(kind="property", source="Hankel recurrences H0' = -H1, H1' = H0 - H1/k (DLMF 10.6.2) against a central "
            "difference of C(k)", tolerance="1e-6 relative (the difference's error, step 1e-5 k)")
def test_theodorsen_derivative_equals_a_central_difference():
    k = np.geomspace(1e-3, 1e3, 13)
    h = 1e-5 * k
    difference = (theodorsen(k + h) - theodorsen(k - h)) / (2.0 * h)
    np.testing.assert_allclose(theodorsen_derivative(k), difference, rtol=1e-6)


@validation(kind="property", source="the k method's eigenproblem (M + rho b^2 Q(k) / (2 k^2)) q = Z K q assembled by "
            "the per-design path (Theodorsen().frequency_domain) and solved by numpy.linalg.eigvals",
            tolerance="1e-12 relative: the same matrices, round-off")
def test_quadratic_is_the_k_method_eigenproblem():
    secs = sections(random_designs(5, seed=7))
    arrays = section_arrays(**{f: np.array([getattr(s, f) for s in secs]) for f in (
        "semichord", "mass_per_span", "pitch_inertia", "elastic_axis", "cg_offset", "plunge_stiffness",
        "pitch_stiffness", "structural_damping")}, density=RHO, lift_slope=2.0 * math.pi)
    t, d = harmonic_batch.coefficients(arrays)
    k = np.array([0.05, 0.3, 1.7, 9.0, 40.0])
    t_val, d_val = harmonic_batch._values(t, d, np.zeros(5), np.log(k))
    for i, section in enumerate(secs):
        fd = Theodorsen().frequency_domain(section, RHO)
        lhs = fd.mass + 0.5 * RHO * B**2 / k[i] ** 2 * fd.aero(np.array([k[i]]))[0]
        z = np.linalg.eigvals(np.linalg.solve(fd.stiffness, lhs))
        assert t_val[i] == pytest.approx(z.sum(), rel=1e-12)
        assert d_val[i] == pytest.approx(z.prod(), rel=1e-12)


def test_growing_at_rest_broadcasts_over_designs():
    """Rows of designs give each row's own answer (the batch applies the p-k rule to all designs at once)."""
    rng = np.random.default_rng(1)
    rows = 1j * rng.uniform(1.0, 2.0, (6, 2)) + np.array([0.0, 1e-9, -1e-3, 0.0, 0.0, 2e-3])[:, None]
    slopes = rng.normal(size=(6, 2)) + 1j * rng.normal(size=(6, 2))
    slopes[3, 1] = np.nan
    each = np.array([growing_at_rest(r, s, DEFAULT_TOLERANCES) for r, s in zip(rows, slopes)])
    assert np.array_equal(growing_at_rest(rows, slopes, DEFAULT_TOLERANCES), each)
    assert each.any() and not each.all()


def test_a_free_plunge_is_refused():
    """The p-k and k methods need every mode oscillatory in vacuo; so does the batch, by name."""
    section = sections([HP | {"structural_damping": 0.0}])[0]
    with pytest.raises(ValueError, match="plunge_stiffness"):
        solve_theodorsen_batch(semichord=1.0, mass_per_span=section.mass_per_span, pitch_inertia=section.pitch_inertia,
                               elastic_axis=-0.2, cg_offset=0.1, plunge_stiffness=0.0,
                               pitch_stiffness=section.pitch_stiffness, density=RHO)


@validation(kind="property", source="dimensional analysis: U_F / (b omega_alpha) and omega_F / omega_alpha depend on the "
            "nondimensional section alone (mu, sigma, r^2, a, x_alpha, g)",
            tolerance="1e-12 relative across b from 0.01 to 30 m and omega_alpha from 0.5 to 10^4 rad/s (round-off)")
def test_reduced_results_do_not_depend_on_units():
    design = {**HP, "structural_damping": 0.01}
    reduced = []
    for b, omega_alpha in ((1.0, 50.0), (0.01, 1e4), (30.0, 0.5)):
        section = TypicalSection.from_nondimensional(**design, semichord=b, pitch_frequency=omega_alpha, density=RHO)
        out = batch([section], speed_max=5.0 * b * omega_alpha)
        reduced.append((out.flutter_speed[0] / (b * omega_alpha), out.flutter_frequency[0] / omega_alpha,
                        out.reduced_frequency[0]))
    np.testing.assert_allclose(reduced[1:], [reduced[0]] * 2, rtol=1e-12)


@validation(kind="property", source="the per-design p-k continuation (numerics.pk_continuation: bordered Newton, "
            "step halving, Hermite dense output) on the Hodges & Pierce section's grid",
            tolerance="4e-6 relative in each root: the batch's Newton stops at a step of 2^-10 |p|, its error "
                      "then of order the square, 2^-20 = 1e-6 |p|")
def test_batched_roots_equal_the_per_design_continuation():
    from wingflutter.flutter.pk import ZERO_SPEED
    from wingflutter.numerics.pk_batch import step_floor, track_roots

    section = TypicalSection.from_nondimensional(**HP, semichord=B, pitch_frequency=OMEGA_ALPHA, density=RHO)
    speeds = np.linspace(0.0, 100.0, 11)
    reference = PK().sweep(Theodorsen().frequency_domain(section, RHO), speeds).mode_eigenvalues
    arrays = section_arrays(**{f: getattr(section, f) for f in ("semichord", "mass_per_span", "pitch_inertia",
                                                                 "elastic_axis", "cg_offset", "plunge_stiffness",
                                                                 "pitch_stiffness", "structural_damping")},
                            density=RHO, lift_slope=2.0 * math.pi)
    rest = ZERO_SPEED * speeds[-1]
    onset = harmonic_batch.harmonic_flutter(arrays, 0.0, speeds[-1])
    start, slopes = harmonic_batch.rest_roots(arrays, onset.still_air, np.array([rest]))
    grid = np.maximum(speeds, rest)[None]
    tracked = track_roots(arrays, start, slopes, grid, step_floor(grid[:, -1]))
    assert not tracked.lost.any()
    np.testing.assert_allclose(tracked.roots[0], reference, rtol=4e-6)


@validation(kind="edge case", source="the per-design p-k continuation (numerics.pk_continuation): where its correction "
            "of a root fails at its smallest step, the root has ceased to exist and the mode turns aperiodic",
            tolerance="the batch's last speed between that continuation's last step with both roots oscillatory, less "
                      "one smallest step (2^-20 of the envelope), and its first step with the mode aperiodic")
def test_the_batched_tracking_ends_a_root_where_the_per_design_continuation_does():
    """On grid steps of 25 m/s, each holding a fold: the step that fails is bisected, never stepped over (design 3
    has a second root beyond its fold, on the S of the fixed point's curve, that a longer step lands on)."""
    from wingflutter.flutter.pk import ZERO_SPEED, still_air_modes
    from wingflutter.numerics import pk_continuation
    from wingflutter.numerics.pk_batch import step_floor, track_roots
    from wingflutter.numerics.pk_equation import PKEquation

    rest = np.array([ZERO_SPEED * SPEED_MAX])
    floor = step_floor(np.array([SPEED_MAX]))
    for design in FOLD_DESIGNS:
        fd = Theodorsen().frequency_domain(TypicalSection(semichord=B, **design), RHO)
        lam0, shapes0, _ = still_air_modes(fd)
        method = PK()
        steps, _ = pk_continuation._continuation(PKEquation(fd), np.arange(0.0, SPEED_MAX + 1.0), lam0, shapes0,
                                                 rest[0], method.tolerance, method.max_iterations)
        ends = next(j for j, s in enumerate(steps) if np.any(s.state != pk_continuation.OSCILLATORY))
        arrays = section_arrays(semichord=B, **design, density=RHO, lift_slope=2.0 * math.pi)
        onset = harmonic_batch.harmonic_flutter(arrays, 0.0, SPEED_MAX)
        start, slopes = harmonic_batch.rest_roots(arrays, onset.still_air, rest)
        tracked = track_roots(arrays, start, slopes, np.array([[rest[0], 25.0, 50.0, 75.0, 100.0, 125.0, 150.0]]), floor)
        np.testing.assert_array_equal(tracked.lost[0], steps[ends].state != pk_continuation.OSCILLATORY)
        assert steps[ends - 1].speed - floor[0] <= tracked.last_speed[0] <= steps[ends].speed


# Random designs of benchmarks/check_batch_agreement.py (seed 1000) on which the batch's label once
# differed from per-design p-k: 80 and 385, whose fixed points form an S (the branch past the fold
# is another, and its frequency's sign change over the fold step was read as a crossing); 323, whose
# pitch root falls steeply through the plunge frequency before it turns aperiodic; 859, whose two
# modes coalesce through a fold (per-design p-k lost both and found no flutter).
S_FOLD_DESIGNS = {
    80: dict(mass_per_span=343.0543735490334, pitch_inertia=79.92779734297031, elastic_axis=0.0955238444368055,
             cg_offset=0.19205167436773074, plunge_stiffness=40875.14737204882, pitch_stiffness=199819.49335742576),
    323: dict(mass_per_span=149.73950310641942, pitch_inertia=51.18870850192073, elastic_axis=0.18941573517081034,
              cg_offset=0.37376390269957405, plunge_stiffness=33545.853458611564, pitch_stiffness=127971.77125480182),
    385: dict(mass_per_span=124.95918926893413, pitch_inertia=34.018571428891995, elastic_axis=-0.16812047140450948,
              cg_offset=0.3709455213123319, plunge_stiffness=23125.4405007083, pitch_stiffness=85046.42857222998),
    859: dict(mass_per_span=300.1082779138473, pitch_inertia=158.68398943745, elastic_axis=-0.4966183084001085,
              cg_offset=0.3417039594643303, plunge_stiffness=298037.3083346277, pitch_stiffness=396709.973593625),
}


@pytest.mark.parametrize("design", sorted(S_FOLD_DESIGNS))
def test_the_batch_labels_designs_past_a_fold_as_per_design_p_k(design):
    fields = dict(semichord=1.0, **S_FOLD_DESIGNS[design])
    per_design = analyze(TypicalSection(**fields), aero=Theodorsen(), method=PK(), flow=Flow(density=1.225))
    batch = solve_theodorsen_batch(**fields, density=1.225, speed_max=250.0, kernel="numpy")
    assert batch.flutter_speed[0] == pytest.approx(per_design.flutter_speed, rel=1e-9)
    assert MECHANISMS[batch.mechanism[0]] == per_design.mechanism
