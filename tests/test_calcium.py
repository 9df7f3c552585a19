"""anguilla.shapes.calcium (Sects. 3.1-3.2): joint geometry, the cascade, and calcium-driven curvature."""
import numpy as np
import pytest
from scipy import integrate

import anguilla
from anguilla.shapes import calcium


def test_exact_torque_tends_to_eq41_for_small_angles():
    h, w, nu, gamma = 0.005, 0.01, 3.0, 0.02
    for psi in (1e-3, 1e-4):
        jt = calcium.joint_torque(psi, 0.3, 0.2, 0.1, h=h, w=w, nu=nu, gamma=gamma)
        # the difference is second order in psi (and in psi * psi_t)
        assert abs(jt.torque - jt.leading_order) < 50 * psi**2 * max(nu, 1.0) * w
    big = calcium.joint_torque(0.5, 0.0, 0.2, 0.1, h=h, w=w, nu=nu)
    assert abs(big.torque - big.leading_order) > 1e-6  # the leading order departs at large angles


def test_collapse_regime_beyond_pi_minus_two_beta():
    h, w = 0.01, 0.005
    beta = np.arctan(h / (2 * w))
    jt = calcium.joint_torque([np.pi - 2 * beta - 0.01, np.pi - 2 * beta + 0.01], [0, 0], 1.0, 1.0, h=h, w=w, nu=1.0)
    assert list(jt.collapsed) == [False, True]
    # both moment arms change sign only past the collapse angle... the left arm vanishes there
    assert jt.arm_left[0] > 0 > jt.arm_left[1]


def test_eq42_recovers_rod_parameters():
    h, w, nu, gamma = 0.005, 0.01, 3.0, 0.02
    fR, fL = 0.3, 0.1
    EI, kappa, delta = calcium.rod_parameters(fR, fL, h=h, w=w, nu=nu, gamma=gamma)
    assert EI == pytest.approx(2 * nu * w**2 - h**2 / 4 * (fR + fL))
    assert delta == pytest.approx(2 * gamma * w**2)
    # the leading-order moment is EI (psi/h - kappa): check at two angles
    for psi in (0.0, 0.02):
        jt = calcium.joint_torque(psi, 0.0, fR, fL, h=h, w=w, nu=nu)
        assert jt.leading_order == pytest.approx(EI * (psi / h - kappa), rel=1e-12, abs=1e-15)


def test_cascade_impulse_response_solves_the_odes():
    c1, c2, c3, c4, c5, c6 = calcium.CASCADE

    def rhs(t, y):
        b, bd, e, ed = y
        return [bd, -c1 * bd - c2 * b, ed, -c4 * ed - c5 * e + c6 * b]

    # a unit impulse in u gives beta'(0+) = c3 (time in ms, the cascade's units)
    tau = np.linspace(0, 300, 31)
    sol = integrate.solve_ivp(rhs, (0, 300), [0, c3, 0, 0], t_eval=tau, rtol=1e-11, atol=1e-14)
    eta, eta_t = calcium.impulse_response(tau / 1000.0)
    np.testing.assert_allclose(eta, sol.y[2], rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(eta_t / 1000.0, sol.y[3], rtol=1e-7, atol=1e-11)
    assert np.all(calcium.impulse_response(np.array([-1.0]))[0] == 0)


def test_periodic_steady_state_is_the_superposition_of_all_past_bursts():
    spikes = calcium.burst_times(2.0, 0.4, 25.0)
    T = 0.5
    t = np.linspace(0, 0.5, 11)
    eta, _ = calcium.periodic_eta(t, spikes, T)
    # direct superposition over 20 past periods (the slowest mode decays in ~30 ms)
    past = np.concatenate([spikes - k * T for k in range(20)])
    direct = sum(calcium.impulse_response(t - tk)[0] for tk in past)
    np.testing.assert_allclose(eta, direct, rtol=1e-5)


def test_left_and_right_in_antiphase_and_curvature_travels():
    act = calcium.MuscleActivation(spike_rate=20.0, gain=0.001)
    s = np.linspace(0, 0.2, 9)
    k0 = act(s, 0.1)
    np.testing.assert_allclose(act(s, 0.1 + act.period / 2), -k0, atol=1e-12)  # antiphase
    np.testing.assert_allclose(act(s + 0.05, 0.1 + 0.05 / act.wave_speed), k0, atol=1e-12)  # travels
    eps = 1e-6
    np.testing.assert_allclose(act.rate(s, 0.1), (act(s, 0.1 + eps) - act(s, 0.1 - eps)) / (2 * eps),
                               rtol=1e-5, atol=1e-6)


def test_more_spikes_raise_curvature():
    lo = calcium.MuscleActivation(spike_rate=10.0, gain=0.001)
    hi = calcium.MuscleActivation(spike_rate=30.0, gain=0.001)
    t = np.linspace(0, 0.5, 200)
    assert np.max(np.abs(hi(np.zeros_like(t), t))) > np.max(np.abs(lo(np.zeros_like(t), t)))


def test_calcium_activation_swims_forward_in_the_simulator():
    act = calcium.MuscleActivation(amplitude=0.025)
    res = anguilla.simulate(activation=act, n_links=20, t_end=4.0)
    assert 0.1 < res.mas < 0.8 and abs(abs(res.heading) - np.pi) < np.radians(30)


@pytest.mark.parametrize("kwargs,match", [
    (dict(spike_rate=-1.0, gain=1.0), r"spike_rate = -1\.0"),
    (dict(duty_cycle=1.5, gain=1.0), r"duty_cycle = 1\.5"),
    (dict(), r"give exactly one of gain"),
    (dict(gain=1.0, asymmetry=2.0), r"asymmetry = 2\.0"),
])
def test_bad_input_raises_clear_errors(kwargs, match):
    with pytest.raises(ValueError, match=match):
        calcium.MuscleActivation(**kwargs)


def test_spike_positions_and_lag():
    l, duty, f, rate = 0.2, 0.4, 2.0, 20.0
    act = calcium.MuscleActivation(l, spike_rate=rate, duty_cycle=duty, burst_frequency=f, gain=0.001)
    right, left = act.spike_positions()
    # rate * duty / f spikes per burst; a burst starting at the head at t = 0 has travelled
    # back along xi = s - u t, so at t = 0 its spikes fill [l - duty l, l) (one wavelength per
    # body); the left side's fill the same length half a body earlier
    assert right.size == left.size == round(rate * duty / f)
    assert np.all((right > l - duty * l) & (right < l))
    assert np.all((left > l / 2 - duty * l) & (left < l / 2))
    np.testing.assert_allclose(np.diff(right), duty * l / right.size, rtol=1e-12)  # evenly spaced
    # the curvature peaks after mid-burst, within the period, and the lag is the same along the body
    lag = act.curvature_lag()
    assert 0 < lag < act.period / 2
    t = np.arange(4000) * act.period / 4000
    s = 0.13
    k = act(np.full_like(t, s), t)
    assert np.mod(t[np.argmax(k)] - s / act.wave_speed - 0.5 * (act.spikes[0] + act.spikes[-1]),
                  act.period) == pytest.approx(lag, abs=2 * act.period / 4000)


def test_softening_fraction():
    f = calcium.softening_fraction([10.0, -20.0], 0.01, 0.005, muscle_arm=0.5)
    np.testing.assert_allclose(f, 0.005**2 * np.array([10.0, 20.0]) / (4 * 0.5 * 0.01))
    # it equals the relative loss of EI in (42) for non-overlapping activity (f_R + f_L = |f_R - f_L|)
    h, w, nu = 0.005, 0.01, 3.0
    EI0 = 2 * nu * w**2
    fR, fL = 0.2, 0.0
    EI, kappa, _ = calcium.rod_parameters(fR, fL, h=h, w=w, nu=nu)
    # kappa of (42) without softening is (fR - fL) / (2 nu w)
    assert 1 - EI / EI0 == pytest.approx(float(calcium.softening_fraction((fR - fL) / (2 * nu * w), w, h)))
    with pytest.raises(ValueError, match="width = 0.0"):
        calcium.softening_fraction(1.0, 0.0, 0.005)


@pytest.mark.parametrize("psi", [0.0, 0.4, -1.1, 1.3])  # both elements of positive length
def test_drawn_geometry_has_the_extensions_and_moment_arms_of_eqs_39_40(psi):
    h, w = 0.01, 0.006
    g = calcium.joint_geometry(psi, h, w)
    eR, eL = calcium.extensions(psi, h, w)
    LR, LL = calcium.moment_arms(psi, h, w)
    for el, eps, arm in (("element_R", eR, LR), ("element_L", eL, LL)):
        a, b = g[el]
        assert np.linalg.norm(b - a) == pytest.approx(h * (1 + eps), abs=1e-15)
        # distance of the element's line from the joint
        u, v = b - a, -a
        d = abs(u[0] * v[1] - u[1] * v[0]) / np.linalg.norm(u)
        assert d == pytest.approx(abs(arm), abs=1e-15)


def test_area_scaling_43_tends_to_the_continuum_limits_48():
    alpha, a, b, nubar = 0.8, 0.012, 0.01, 2.0e5
    fR, fL = 3.0e3, 1.0e3
    EI0, k0 = calcium.area_scaled_parameters(fR, fL, muscle_arm=alpha, height=a, width=b, stiffness_density=nubar)
    assert EI0 == pytest.approx(2 * alpha**3 * nubar * a * b**3)
    assert k0 == pytest.approx((fR - fL) / (2 * alpha * nubar * b))
    # E = 8 alpha^3 nubar / pi with I = pi a b^3 / 4
    assert EI0 == pytest.approx(8 * alpha**3 * nubar / np.pi * np.pi * a * b**3 / 4)
    errs = []
    for h in (0.004, 0.002):
        EI, k = calcium.area_scaled_parameters(fR, fL, muscle_arm=alpha, height=a, width=b,
                                              stiffness_density=nubar, h=h)
        errs.append(abs(EI / EI0 - 1))
        assert EI < EI0 and k > k0  # softening: less stiffness, more curvature
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=1e-9)  # the softening term is O(h^2)
