"""anguilla.units: the one place that converts between SI and the paper's units."""
import numpy as np
import pytest

from anguilla.common import units


def test_conversions_are_exact_inverses_and_have_the_right_size():
    assert units.from_cm(20.0) == pytest.approx(0.2, rel=1e-15)
    assert units.to_cm(0.2) == pytest.approx(20.0, rel=1e-15)
    assert units.from_mpa(0.7) == pytest.approx(0.7e6, rel=1e-15)
    assert units.to_mpa(0.7e6) == pytest.approx(0.7, rel=1e-15)
    x = np.array([0.0, 1.5, 1e-4, 123.0])
    np.testing.assert_allclose(units.to_cm(units.from_cm(x)), x, rtol=1e-15)
    np.testing.assert_allclose(units.to_mpa(units.from_mpa(x)), x, rtol=1e-15)


def test_constants_in_si():
    # 40 cm/s (the paper's u) in m/s; 1 g/cm^3 in kg/m^3; 1 ms in s
    assert 40 * units.CM_PER_S == pytest.approx(0.4)
    assert units.G_PER_CM3 == 1e3 and units.MS == 1e-3
    # water at room temperature: mu = 1 cP, rho = 1 g/cm^3 (Sect. 4.3)
    assert units.WATER_VISCOSITY == 1e-3 and units.WATER_DENSITY == 1 * units.G_PER_CM3
