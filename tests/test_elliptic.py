"""anguilla.elliptic: Jacobi functions, complete integrals and the nome against scipy, mpmath and limits."""
import math

import mpmath
import numpy as np
import pytest
from scipy import special

from anguilla.theory import elliptic

DPS = 40


# --- the modulus/parameter convention ------------------------------------------------------
def test_modulus_convention_matches_scipy_parameter():
    for k in (0.0, 0.3, 0.9, 0.999):
        assert elliptic.ellipk(k) == pytest.approx(special.ellipk(k * k), rel=1e-15)
        assert elliptic.ellipe(k) == pytest.approx(special.ellipe(k * k), rel=1e-15)
        sn, cn, dn, _ = special.ellipj(0.7, k * k)
        assert elliptic.sn(0.7, k) == pytest.approx(sn, rel=1e-14)
        assert elliptic.cn(0.7, k) == pytest.approx(cn, rel=1e-14)
        assert elliptic.dn(0.7, k) == pytest.approx(dn, rel=1e-14)


def test_limits_of_jacobi_functions():
    u = np.linspace(-3, 3, 7)
    np.testing.assert_allclose(elliptic.sn(u, 0.0), np.sin(u), atol=1e-15)
    np.testing.assert_allclose(elliptic.cn(u, 1.0), 1 / np.cosh(u), rtol=1e-14)
    np.testing.assert_allclose(elliptic.amplitude(u, 1.0), 2 * np.arctan(np.tanh(u / 2)), rtol=1e-14)
    assert elliptic.ellipk(0.0) == pytest.approx(math.pi / 2, rel=1e-16)


def test_amplitude_is_continuous_and_consistent():
    u = np.linspace(-20, 20, 401)
    am = elliptic.amplitude(u, 0.95)
    assert np.all(np.diff(am) > 0)
    np.testing.assert_allclose(np.sin(am), elliptic.sn(u, 0.95), atol=1e-14)
    np.testing.assert_allclose(np.cos(am), elliptic.cn(u, 0.95), atol=1e-14)


def test_nome_against_its_definition():
    with mpmath.workdps(DPS):
        for k in ("0.1", "0.5", "0.99"):
            k = mpmath.mpf(k)
            q = elliptic.nome(k, dps=DPS)
            direct = mpmath.exp(-mpmath.pi * mpmath.ellipk(1 - k**2) / mpmath.ellipk(k**2))
            assert abs(q - direct) < mpmath.mpf(10) ** (-DPS + 2)
            # and as the base of the theta-function identity k = theta2^2 / theta3^2
            assert abs(mpmath.jtheta(2, 0, q) ** 2 / mpmath.jtheta(3, 0, q) ** 2 - k) < \
                mpmath.mpf(10) ** (-DPS + 3)
