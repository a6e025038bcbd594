"""The Hodges & Pierce typical section (docs/references.md, section 1) shared by tests.

``HP`` holds its nondimensional parameters (mu = 20, omega_h/omega_alpha = 0.4, r^2 = 0.24,
a = -0.2, x_alpha = 0.1). ``SECTION_TOML`` is the ``[section]`` table of a case file that makes it
dimensional with b = 1 m [m] and omega_alpha = 50 rad/s [rad/s] (U_F about 108 m/s at sea level);
:func:`case_toml` completes it to the case files the CLI and hardening tests write.
"""

HP = dict(mass_ratio=20.0, frequency_ratio=0.4, radius_of_gyration_squared=6.0 / 25.0, elastic_axis=-0.2, cg_offset=0.1)

SEA_LEVEL_DENSITY = 1.225
"""rho [kg/m^3] of the ``[flow]`` tables."""

SECTION_TOML = """\
[section]
semichord = 1.0
mass_ratio = 20.0
radius_of_gyration_squared = 0.24
elastic_axis = -0.2
cg_offset = 0.1
frequency_ratio = 0.4
pitch_frequency = 50.0
"""

PLANFORM_SECTION_TOML = """\
[planform_section]
planform = "trapezoidal"
area = 22.5
aspect_ratio = 7.0
taper_ratio = 0.316
wing_loading = 122.0
elastic_axis = -0.2
cg_offset = 0.1
bending_stiffness = 8.0e6
torsional_stiffness = 5.0e5
"""
"""A ``[planform_section]`` table: a trapezoidal wing of 22.5 m^2, AR 7, taper 0.316 (a light aircraft's)."""

QUASI_STEADY_TOML = """\
[aero]
model = "quasi-steady"
apparent_mass = true
"""


def flow_toml(*, speed_max: float, speed_step: float) -> str:
    """``[flow]`` table at sea level with a speed grid from 0 to ``speed_max`` [m/s] by ``speed_step`` [m/s]."""
    return f"[flow]\ndensity = {SEA_LEVEL_DENSITY!r}\nspeed_max = {speed_max!r}\nspeed_step = {speed_step!r}\n"


def case_toml(*, speed_max: float, speed_step: float, aero: str = QUASI_STEADY_TOML) -> str:
    """Case-file text: ``SECTION_TOML``, :func:`flow_toml`, then ``aero`` (none if empty)."""
    text = SECTION_TOML + "\n" + flow_toml(speed_max=speed_max, speed_step=speed_step)
    return text + ("\n" + aero if aero else "")


def goland_wing_table(*, bending_modes: int, torsion_modes: int) -> str:
    """The Goland wing's ``[wing]`` table (docs/references.md) with that many assumed modes."""
    return f"""\
[wing]
planform = "rectangular"
semi_span = 6.096
chord = 1.8288
elastic_axis = -0.34
cg_offset = 0.2
mass_per_span = 35.71
pitch_inertia = 8.64
bending_stiffness = 9.77e6
torsional_stiffness = 0.987e6
bending_modes = {bending_modes}
torsion_modes = {torsion_modes}
"""


def goland_wing_toml(*, modes: int, flow: str) -> str:
    """A Goland-wing case file (docs/references.md) with ``modes`` bending and ``modes`` torsion
    assumed modes and the ``[flow]`` table text ``flow``."""
    return goland_wing_table(bending_modes=modes, torsion_modes=modes) + f"\n[flow]\n{flow}"
