"""The compiled kernels (anguilla.rod._kernels) against the numpy/Python routes they replace."""
import numpy as np
import pytest

import anguilla
from helpers import rod_state  # tests/helpers.py (tests/ is on sys.path under pytest)
from anguilla.rod import _kernels, body as bodymod, mechanics
from anguilla.simulator import simulation


@pytest.mark.parametrize("n", [2, 3, 12])
def test_compiled_reduced_solver_matches_the_augmented_system(n):
    # the kernel eliminates the translational unknowns and solves a 3-band system without
    # pivoting; it must agree with the 5-band augmented system solved by LAPACK (rod.py)
    rng = np.random.default_rng(3)
    body = bodymod.make_body(n_links=n, taper=0.4)
    phi = rng.normal(size=n)
    w = body.inertia * (1 + rng.uniform(size=n))
    off = -rng.uniform(size=n - 1) * body.inertia.mean() * 0.3
    rx, ry, rphi = rng.normal(size=n) * 1e-3, rng.normal(size=n) * 1e-3, rng.normal(size=n) * 1e-6
    cx, cy = rng.normal(size=n - 1), rng.normal(size=n - 1)
    ax, ay, aphi, _, _ = mechanics.solve_augmented(body, phi, w, off, rx, ry, rphi, cx, cy)
    band = np.zeros((3 * n - 2, 2 * _kernels.BANDS + 1))
    out = rphi.copy()
    ax1, ay1 = _kernels.reduced_solve(band, np.zeros(3 * n - 2), np.sin(phi), np.cos(phi), body.h,
                                      body.mass, w, off, rx, ry, out, cx, cy)
    np.testing.assert_allclose(out, aphi, rtol=1e-10, atol=1e-12 * np.abs(aphi).max())
    assert ax1 == pytest.approx(ax[0], rel=1e-10, abs=1e-12)
    assert ay1 == pytest.approx(ay[0], rel=1e-10, abs=1e-12)


@pytest.mark.parametrize("n", [2, 3, 12])
def test_compiled_solver_with_added_mass_matches_the_augmented_system(n):
    # with the reactive model's added mass the kernel's 2 x 2 elimination (4 bands) must agree
    # with the augmented system of rod.py, where the added mass is a block of the matrix
    from anguilla.fluids import reactive

    rng = np.random.default_rng(5)
    body = bodymod.make_body(n_links=n, taper=0.4)
    links = reactive.LinkModel.for_body(body)
    phi = rng.normal(size=n)
    w = body.inertia * (1 + rng.uniform(size=n))
    off = -rng.uniform(size=n - 1) * body.inertia.mean() * 0.3
    rx, ry, rphi = rng.normal(size=n) * 1e-3, rng.normal(size=n) * 1e-3, rng.normal(size=n) * 1e-6
    cx, cy = rng.normal(size=n - 1), rng.normal(size=n - 1)
    ax, ay, aphi, _, _ = mechanics.solve_augmented(body, phi, w, off, rx, ry, rphi, cx, cy, added_mass=links.mass_per_length)
    band = np.zeros((3 * n - 2, 2 * _kernels.BANDS_ADDED + 1))
    out = rphi.copy()
    ax1, ay1 = _kernels.reduced_solve_added(band, np.zeros(3 * n - 2), np.sin(phi), np.cos(phi), body.h,
                                            body.mass, links.normal_mass, w + links.rotary_inertia, off,
                                            rx, ry, out, cx, cy)
    np.testing.assert_allclose(out, aphi, rtol=1e-10, atol=1e-12 * np.abs(aphi).max())
    assert ax1 == pytest.approx(ax[0], rel=1e-10, abs=1e-12)
    assert ay1 == pytest.approx(ay[0], rel=1e-10, abs=1e-12)
    # and the compiled explicit forces are the link model's
    phid, vx1, vy1 = rng.normal(size=n) * 3, 0.1, -0.05
    vx, vy = mechanics.velocities(body.h, vx1, vy1, phi, phid)
    fx, fy, tq = np.zeros(n), np.zeros(n), np.zeros(n)
    _kernels.reactive_forces(body.h, links.mass_per_length, np.sin(phi), np.cos(phi), phid, vx, vy, fx, fy, tq)
    for mine, ref in zip((fx, fy, tq), links.forces(phi, phid, vx, vy)):
        np.testing.assert_allclose(mine, ref, rtol=1e-12, atol=1e-15)


def test_compiled_loop_equals_python_loop_with_the_same_drag():
    # Taylor's drag as a plain callable (no .taylor attribute) takes the Python loop
    body = bodymod.make_body(n_links=10)
    plain = simulation.taylor_drag_law(body)
    law = lambda *args: plain(*args)  # noqa: E731
    a = anguilla.simulate(n_links=10, t_end=0.2, dt=5e-4)
    b = anguilla.simulate(n_links=10, t_end=0.2, dt=5e-4, fluid=law)
    # the same arithmetic in another order: round-off only (angles are O(1), 400 steps)
    np.testing.assert_allclose(a.phi, b.phi, rtol=0, atol=1e-10)
    np.testing.assert_allclose(a.com, b.com, rtol=0, atol=1e-12)


def test_compiled_right_hand_side_equals_the_numpy_accelerations():
    rng = np.random.default_rng(3)
    body = bodymod.make_body(n_links=13, taper=0.4)
    phi, phid, vx1, vy1, kappa = rod_state(13, rng)
    y = np.concatenate([[0.01, -0.02], phi, [vx1, vy1], phid])
    out = _kernels.rhs(body.h, body.mass, body.inertia, body.EI, body.delta, body.a_nodes, True,
                       1e3, 1e-3, 1.0, y, kappa, np.zeros_like(y))
    ax, ay, aphi = mechanics.accelerations(body, phi, phid, vx1, vy1, kappa, simulation.taylor_drag_law(body))
    np.testing.assert_allclose(out[:15], y[15:], rtol=0, atol=0)
    scale = np.abs(aphi).max()
    np.testing.assert_allclose(out[17:], aphi, rtol=0, atol=1e-11 * scale)
    assert abs(out[15] - ax) < 1e-11 * max(1, abs(ax)) * 1e3 and abs(out[16] - ay) < 1e-11 * max(1, abs(ay)) * 1e3
