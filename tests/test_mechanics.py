"""The rod's equations of motion (Sect. 3, App. B, Sect. 4.2): the banded system against the literal
Appendix B, the augmented system, conservation laws, energy balance and constraints."""
import numpy as np
import pytest

import anguilla
from helpers import rod_state  # tests/helpers.py (tests/ is on sys.path under pytest)
from anguilla.rod import body as bodymod, mechanics
from anguilla.simulator import simulation


@pytest.mark.parametrize("kwargs", [dict(), dict(taper=0.6), dict(taper=0.5, circular=False, height=0.013),
                                    dict(n_links=3, damping=1e-5)])
def test_banded_accelerations_equal_literal_appendix_b(kwargs):
    rng = np.random.default_rng(42)
    body = bodymod.make_body(**{"n_links": 17, **kwargs})
    for _ in range(5):
        phi, phid, vx1, vy1, kappa = rod_state(body.n_links, rng)
        a = mechanics.accelerations(body, phi, phid, vx1, vy1, kappa, simulation.taylor_drag_law(body))
        b = mechanics.accelerations_appendix_b(body, phi, phid, vx1, vy1, kappa, simulation.taylor_drag_law(body))
        scale = np.max(np.abs(b[2]))
        np.testing.assert_allclose(a[2], b[2], rtol=0, atol=1e-11 * scale)
        assert abs(a[0] - b[0]) <= 1e-11 * max(1.0, abs(b[0])) * 1e3
        assert abs(a[1] - b[1]) <= 1e-11 * max(1.0, abs(b[1])) * 1e3


def test_augmented_solution_satisfies_the_equations_of_motion():
    # (29)-(31) with the constraint forces, and the differentiated constraints (28)
    rng = np.random.default_rng(1)
    body = bodymod.make_body(n_links=9, taper=0.3)
    phi, phid, vx1, vy1, kappa = rod_state(9, rng)
    h = body.h
    el, dm = mechanics.joint_moments(body, phi, phid, kappa)
    cx, cy = mechanics.constraint_rhs(h, phi, phid)
    wx, wy = rng.normal(size=9), rng.normal(size=9)
    ax, ay, aphi, f, g = mechanics.solve_augmented(body, phi, body.inertia, np.zeros(8), h * wx, h * wy,
                                             mechanics.moment_torques(el + dm), cx, cy)
    F = np.concatenate([[0], f, [0]])
    G = np.concatenate([[0], g, [0]])
    np.testing.assert_allclose(body.mass * ax, h * wx + F[1:] - F[:-1], atol=1e-12)  # (29)
    np.testing.assert_allclose(body.mass * ay, h * wy + G[1:] - G[:-1], atol=1e-12)  # (30)
    torque = mechanics.moment_torques(el + dm) + 0.5 * h * ((G[1:] + G[:-1]) * np.cos(phi)
                                                      - (F[1:] + F[:-1]) * np.sin(phi))
    np.testing.assert_allclose(body.inertia * aphi, torque, atol=1e-12 * np.abs(torque).max())  # (31)
    # second derivative of (28)
    c, s = np.cos(phi), np.sin(phi)
    lhs = np.diff(ax) + 0.5 * h * (s[:-1] * aphi[:-1] + s[1:] * aphi[1:])
    np.testing.assert_allclose(lhs, cx, atol=1e-12)


def _curved_at_rest(n):
    phi = 0.6 * np.cos(np.pi * np.arange(n) / n)
    return {"q": np.concatenate([[0.0, 0.0], phi])}


def test_conservation_of_energy_and_momenta_free_undamped_rod():
    """Sect. 4.2: no fluid, no damping, straight preferred shape, curved initial shape at rest."""
    n = 10
    res = anguilla.simulate(n_links=n, activation=lambda s, t: np.zeros_like(s), fluid=False,
                            damping=0.0, t_end=0.1, method="DOP853", rtol=1e-11, atol=1e-14,
                            initial_state=_curved_at_rest(n))
    En = res.energy_errors()
    assert En.max() < 2e-7 and En.mean() < 1e-7  # the paper's measures (56)
    vx, vy = res.midpoint_velocities()
    x, y = res.midpoints()
    L = res.angular_momentum()
    L_scale = np.sum(np.abs(res.body.inertia * res.phid) + res.body.mass * np.abs(x * vy - vx * y), axis=1).max()
    assert np.ptp(L) / L_scale < 2e-5
    P = res.linear_momentum()
    P_scale = np.sum(res.body.mass * np.hypot(vx, vy), axis=1).max()
    assert np.abs(P).max() / P_scale < 2e-5
    assert res.energy()[0] > 0 and np.ptp(res.energy()) / res.energy()[0] < 1e-8


def test_sbdf2_energy_error_falls_at_second_order():
    n = 10
    errs = []
    for dt in (4e-5, 2e-5):
        res = anguilla.simulate(n_links=n, activation=lambda s, t: np.zeros_like(s), fluid=False,
                                damping=0.0, t_end=0.05, dt=dt, output_interval=2e-4,
                                initial_state=_curved_at_rest(n))
        H = res.energy()
        errs.append(abs(H[-1] - H[0]) / H[0])
    assert errs[0] / errs[1] > 3.0  # ~ 4 for a second-order loss


def test_straight_rod_given_a_velocity_keeps_it():
    n = 8
    v = np.zeros(n + 2)
    v[:2] = (0.3, -0.1)
    res = anguilla.simulate(n_links=n, activation=lambda s, t: np.zeros_like(s), fluid=False,
                            t_end=0.5, initial_state={"q": np.zeros(n + 2), "v": v})
    np.testing.assert_allclose(res.com_velocity, np.broadcast_to([0.3, -0.1], res.com_velocity.shape),
                               atol=1e-13)
    np.testing.assert_allclose(res.phi, 0.0, atol=1e-13)


def test_energy_balance_with_fluid_damping_and_activation():
    # dH/dt = R (anguilla.rod.mechanics); with the accurate reference integrator the trapezoidal measure is
    # small, and it shrinks like tau^2 while the rectangle rule of (56) shrinks like tau
    res = anguilla.simulate(n_links=6, t_end=0.2, method="Radau", rtol=1e-10, atol=1e-13,
                            output_interval=1e-3)
    rect = res.energy_errors("rectangle")[50:]
    trap = res.energy_errors("trapezoid")[50:]
    assert trap.max() < 0.05 * rect.max()
    assert np.median(trap) < 1e-4


def test_constraints_hold_to_round_off():
    res = anguilla.simulate(n_links=20, t_end=1.0)
    x, y = res.midpoints()
    h = res.body.h
    c, s = np.cos(res.phi), np.sin(res.phi)
    np.testing.assert_allclose(np.diff(x, axis=1), 0.5 * h * (c[:, :-1] + c[:, 1:]), atol=1e-15)
    np.testing.assert_allclose(np.diff(y, axis=1), 0.5 * h * (s[:, :-1] + s[:, 1:]), atol=1e-15)
