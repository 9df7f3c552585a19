"""Preferred curvatures (Sect. 3.3, eqs. 41-42, 47-49): taper, the intrinsic sine, softening, the protocol."""
import numpy as np
import pytest

import anguilla
from helpers import rod_state  # tests/helpers.py (tests/ is on sys.path under pytest)
from anguilla.shapes import curvature
from anguilla.rod import body as bodymod, mechanics
from anguilla.simulator import simulation


def test_tapered_constant_activation_has_growing_curvature():
    body = bodymod.make_body(taper=0.5)
    ca = curvature.sine_activation(0.02, body, variant="constant-activation")
    cc = curvature.sine_activation(0.02, body, variant="constant-curvature")
    s = body.s_joints
    ratio = ca(s, 0.123) / cc(s, 0.123)
    np.testing.assert_allclose(ratio, 1 / (1 - 0.5 * s / 0.2), rtol=1e-12)


def test_intrinsic_sine_curvature_integrates_to_the_sine():
    act = curvature.SineCurvature(0.03, 0.2)
    z = np.linspace(0, 0.2, 4001)
    k = act.intrinsic(z)
    phi = np.concatenate([[0], np.cumsum((k[1:] + k[:-1]) / 2 * np.diff(z))])
    # at zeta = 0 the sine crosses y = 0 with slope 2 pi B / lambda
    phi += np.arctan(2 * np.pi * act.b_over_lambda)
    x = np.concatenate([[0], np.cumsum((np.cos(phi[1:]) + np.cos(phi[:-1])) / 2 * np.diff(z))])
    y = np.concatenate([[0], np.cumsum((np.sin(phi[1:]) + np.sin(phi[:-1])) / 2 * np.diff(z))])
    assert x[-1] == pytest.approx(act.wavelength, rel=1e-6)  # one wavelength per arc length l
    np.testing.assert_allclose(y, 0.03 * np.sin(2 * np.pi * x / act.wavelength), atol=2e-7)
    # kappa_t = -u kappa0'(zeta) (travelling wave)
    s = np.linspace(0, 0.2, 7)
    eps = 1e-6
    fd = (act(s, 0.1 + eps) - act(s, 0.1 - eps)) / (2 * eps)
    np.testing.assert_allclose(act.rate(s, 0.1), fd, rtol=1e-6, atol=1e-6)


def test_softening_effect_vanishes_with_refinement():
    diff = []
    for n in (10, 20):
        a = anguilla.simulate(n_links=n, t_end=6.0)
        b = anguilla.simulate(n_links=n, t_end=6.0, softening=True)
        diff.append(abs(b.mas - a.mas))
    assert diff[0] > 1e-3 and diff[1] < diff[0] / 4  # O(h^2) terms


def test_softening_that_destroys_the_stiffness_is_a_clear_error():
    # a rod this coarse is refused as crumpling first (6.1 rad per link); allowed, the softening's
    # own failure is what stops it
    with pytest.raises(anguilla.SimulationError, match="crumples"):
        anguilla.simulate(n_links=3, amplitude=0.045, t_end=0.1, softening=True)
    with pytest.warns(anguilla.DiscretisationWarning), \
            pytest.raises(anguilla.SimulationError, match="bending stiffness became <= 0"):
        anguilla.simulate(n_links=3, amplitude=0.045, t_end=0.1, softening=True, allow_unreliable=True)


def test_softened_moments_equal_the_muscle_model_route_of_eqs_41_42():
    # the simulator replaces EI -> EI (1 - h^2|kappa|/(4 alpha b)), kappa -> kappa/(1 - ...);
    # Appendix B with the moments of the link/muscle model (41)-(42) must give the same motion
    import dataclasses

    rng = np.random.default_rng(7)
    body = bodymod.make_body(n_links=10, taper=0.5, circular=False, height=0.012)
    alpha = 0.8
    soft = body.h**2 / (4 * alpha * body.b_joints)
    for _ in range(4):
        phi, phid, vx1, vy1, kappa = rod_state(10, rng)
        kappa = kappa * 0.5
        factor = 1 - soft * np.abs(kappa)
        assert np.all(factor > 0)
        softened = dataclasses.replace(body, EI=body.EI * factor)
        a = mechanics.accelerations(softened, phi, phid, vx1, vy1, kappa / factor, simulation.taylor_drag_law(body))
        b = mechanics.accelerations_appendix_b(body, phi, phid, vx1, vy1, kappa, simulation.taylor_drag_law(body),
                                         muscle_arm=alpha)
        np.testing.assert_allclose(a[2], b[2], rtol=0, atol=1e-10 * np.abs(b[2]).max())


def test_any_object_with_the_curvature_protocol_is_an_activation():
    class Standing:  # the example of curvature.Curvature's docstring
        frequency = 2.0

        def __call__(self, s, t):
            return 30.0 * np.sin(np.pi * s / 0.2) * np.sin(4 * np.pi * t)

        def prepare(self, s):
            s = np.asarray(s, float)
            shape = 30.0 * np.sin(np.pi * s / 0.2)
            return lambda t: (shape * np.sin(4 * np.pi * t), shape * 4 * np.pi * np.cos(4 * np.pi * t))

    assert isinstance(Standing(), curvature.Curvature)
    assert isinstance(curvature.sine_activation(0.02, bodymod.make_body()), curvature.Curvature)
    res = anguilla.simulate(activation=Standing(), t_end=1.0, n_links=10)
    assert res.complete and np.all(np.isfinite(res.phi))


def test_midline_curvature_has_the_given_midline_as_its_intrinsic_shape():
    env = curvature.exponential_envelope(2.0, 0.2)
    errors = []
    for points in (4001, 16001):
        errors.append(_midline_error(curvature.MidlineCurvature(0.02, 0.15, 0.2, envelope=env,
                                                                 points=points)))
    # second order in the x grid of the curvature (np.gradient, linear interpolation)
    assert errors[0] < 1e-4 * 0.02 and errors[1] < errors[0] / 8
    m = curvature.MidlineCurvature(0.02, 0.15, 0.2, frequency=2.0, envelope=env)
    s = np.linspace(0.0, 0.2, 4001)
    # the rate is the time derivative; the Fourier series in time matches direct evaluation
    ev = m.prepare(s[1:-1:100])
    k, kt = ev(0.377)
    np.testing.assert_allclose(k, m(s[1:-1:100], 0.377), atol=1e-5 * np.max(np.abs(k)))
    fd = (m(s[1:-1:100], 0.377 + 1e-5) - m(s[1:-1:100], 0.377 - 1e-5)) / 2e-5
    np.testing.assert_allclose(kt, fd, atol=1e-3 * np.max(np.abs(kt)))
    res = anguilla.simulate(activation=m, n_links=10, t_end=1.0)
    assert res.wave_speed == pytest.approx(0.3) and res.complete


def _midline_error(m):
    """Largest distance (m) between the midline and the curve integrated from m's curvature."""
    s = np.linspace(0.0, 0.2, 20001)
    worst = 0.0
    for t in (0.0, 0.13):
        kappa = m(s, t)
        # start at the head with the midline's own slope, integrate the curvature along s
        x0 = np.linspace(0, 1e-6, 3)
        slope = np.diff(m.midline(x0, t))[0] / np.diff(x0)[0]
        theta = np.arctan(slope) + np.concatenate([[0], np.cumsum(0.5 * (kappa[1:] + kappa[:-1]) * np.diff(s))])
        x = np.concatenate([[0], np.cumsum(0.5 * (np.cos(theta[1:]) + np.cos(theta[:-1])) * np.diff(s))])
        y = m.midline(0.0, t) + np.concatenate(
            [[0], np.cumsum(0.5 * (np.sin(theta[1:]) + np.sin(theta[:-1])) * np.diff(s))])
        worst = max(worst, float(np.max(np.abs(y - m.midline(x, t)))))
    return worst


def test_envelope_multiplies_the_preferred_curvature():
    env = curvature.exponential_envelope(2.0, 0.2)
    assert env(0.2) == 1.0 and env(0.0) == pytest.approx(np.exp(-2.0))
    body = bodymod.make_body(n_links=10)
    plain = curvature.sine_activation(0.02, body)
    shaped = curvature.sine_activation(0.02, body, envelope=env)
    s = body.s_joints
    np.testing.assert_allclose(shaped(s, 0.1), env(s) * plain(s, 0.1), rtol=1e-12, atol=1e-12)
    # constant activation and envelope combine
    taper = bodymod.make_body(n_links=10, taper=0.5)
    both = curvature.sine_activation(0.02, taper, variant="constant-activation", envelope=env)
    alone = curvature.sine_activation(0.02, taper, variant="constant-activation")
    np.testing.assert_allclose(both(s, 0.1), env(s) * alone(s, 0.1), rtol=1e-12, atol=1e-12)
    # a flat envelope is the base case, in the simulator too
    flat = anguilla.simulate(n_links=10, t_end=1.0, envelope=curvature.exponential_envelope(0.0, 0.2))
    assert flat.mas == anguilla.simulate(n_links=10, t_end=1.0).mas
    with pytest.raises(ValueError, match="envelope = 3.0 must be a callable"):
        anguilla.simulate(envelope=3.0)
    with pytest.raises(ValueError, match="envelope applies to the sine activations"):
        anguilla.simulate(prescribed_shape="sine", envelope=env)
    with pytest.raises(ValueError, match="growth = 99.0 is out of range"):
        curvature.exponential_envelope(99.0, 0.2)
