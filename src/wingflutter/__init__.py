"""wingflutter: aeroelastic flutter analysis of aircraft wings for preliminary design.

Quick start::

    from wingflutter import TypicalSection, QuasiSteady, Flow, analyze
    section = TypicalSection.from_frequencies(semichord=1.0, mass_per_span=77.0, pitch_inertia=18.5,
                                              elastic_axis=-0.2, cg_offset=0.1,
                                              plunge_frequency=20.0, pitch_frequency=50.0)
    result = analyze(section, aero=QuasiSteady(apparent_mass=True), flow=Flow())
    print(result.flutter_speed, result.mechanism)
"""

__version__ = "0.1.0"

from wingflutter.core.validate import InputError  # noqa: E402
from wingflutter.aero.finite_state import Jones, Peters  # noqa: E402
from wingflutter.aero.quasi_steady import QuasiSteady, Steady  # noqa: E402
from wingflutter.aero.theodorsen import Theodorsen  # noqa: E402
from wingflutter.flutter.classify import Classifier  # noqa: E402
from wingflutter.flutter.result import FlutterResult  # noqa: E402
from wingflutter.flutter.analysis import Flow, analyze  # noqa: E402
from wingflutter.flutter.k_method import KMethod  # noqa: E402
from wingflutter.flutter.p_method import PMethod  # noqa: E402
from wingflutter.flutter.pk import PK  # noqa: E402
from wingflutter.core.sweep import SpeedGrid  # noqa: E402
from wingflutter.structure.section import TypicalSection  # noqa: E402

__all__ = [
    "__version__",
    "Classifier",
    "Flow",
    "FlutterResult",
    "InputError",
    "Jones",
    "KMethod",
    "PK",
    "PMethod",
    "Peters",
    "QuasiSteady",
    "SpeedGrid",
    "Steady",
    "Theodorsen",
    "TypicalSection",
    "analyze",
]
