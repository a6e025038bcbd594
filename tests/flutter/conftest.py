"""The section of the frequency-domain method tests (k and p-k), module-scoped because it is immutable."""

import pytest

from wingflutter import TypicalSection

from hp_case import HP, SEA_LEVEL_DENSITY


@pytest.fixture(scope="module")
def section():
    """Hodges & Pierce section with b = 1 m, omega_alpha = 50 rad/s at sea level: U_F is about 108 m/s."""
    return TypicalSection.from_nondimensional(**HP, semichord=1.0, pitch_frequency=50.0, density=SEA_LEVEL_DENSITY)
