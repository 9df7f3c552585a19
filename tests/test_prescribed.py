"""Prescribed shapes (Sect. 4.1): profiles and convergence to Taylor's swimmer."""
import numpy as np
import pytest

import anguilla
from anguilla.theory import taylor
from anguilla.shapes import profiles


def test_prescribed_profiles_have_the_requested_amplitude():
    for shape in profiles.SHAPES:
        p = profiles.Profile(shape, 0.03, 0.2)
        z = np.linspace(0, 0.2, 40001)
        phi, kappa = p(z)
        assert abs(np.mean(phi[:-1])) < 1e-9  # zero mean over a period: no net rotation
        y = np.concatenate([[0], np.cumsum(0.5 * (np.sin(phi[1:]) + np.sin(phi[:-1])) * np.diff(z))])
        assert 0.5 * np.ptp(y) == pytest.approx(0.03, rel=1e-6)
        # kappa is dPhi/dzeta (away from the square wave's jumps)
        dphi = np.gradient(phi, z)
        ok = np.abs(np.diff(kappa, prepend=kappa[0])) < 1e-9
        np.testing.assert_allclose(dphi[ok][5:-5], kappa[ok][5:-5], rtol=1e-4, atol=1e-3)
    sine = profiles.Profile("sine", 0.03, 0.2)
    bl = taylor.b_over_lambda_from_amplitude(0.03, 0.2)
    assert sine(np.array([0.0]))[0][0] == pytest.approx(np.arctan(2 * np.pi * bl), rel=1e-12)
    assert sine.wavelength == pytest.approx(0.2 / taylor.arclength_ratio(bl), rel=1e-8)


def test_prescribed_sine_converges_to_taylor_at_second_order_in_h():
    B = 0.03
    ref = taylor.swimming_speed(taylor.b_over_lambda_from_amplitude(B, 0.2), np.sqrt(8000), "body")
    errors = []
    for n in (25, 50, 100):
        # start at Taylor's speed so that only the small discrete transient remains
        res = anguilla.simulate(prescribed_shape="sine", amplitude=B, n_links=n, t_end=4.0, dt=1e-3,
                                initial_state={"com_velocity": (-ref * 0.4, 0.0)})
        errors.append(abs(res.mas - ref))
        assert abs(abs(res.heading) - np.pi) < 1e-3  # prescribed symmetric shape: straight along -x
    order = np.log2(errors[0] / errors[1]), np.log2(errors[1] / errors[2])
    assert all(1.6 < o < 2.6 for o in order), (errors, order)
    assert errors[-1] < 3e-4


def test_prescribed_shapes_carry_the_requested_wavelengths():
    one = anguilla.simulate(prescribed_shape="sine", amplitude=0.0125, n_links=40, t_end=3.0)
    two = anguilla.simulate(prescribed_shape="sine", amplitude=0.0125, n_links=80, t_end=3.0,
                            wavelengths=2.0)
    assert two.wave_speed == pytest.approx(one.wave_speed / 2)
    # the body wave measured from the midlines is each profile's own wavelength (its x-extent),
    # up to the links being chords of the curve: shorter by O((kappa h)^2 / 24) ~ 1.3e-3 for
    # two waves on 80 links (kappa up to 70 /m, h = 2.5 mm)
    for res, w in ((one, 1.0), (two, 2.0)):
        assert res.kinematics().wavelength == pytest.approx(
            profiles.Profile("sine", 0.0125, 0.2 / w).wavelength, rel=4e-3)
    with pytest.raises(ValueError, match=r"amplitude = 0.03 is out of range: allowed \[0.0, 0.025\)"):
        anguilla.simulate(prescribed_shape="sine", amplitude=0.03, wavelengths=2.0)
