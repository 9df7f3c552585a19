"""The rod simulator (Sect. 3, App. B, Sect. 4.2): equivalences, conservation, balance, symmetry."""
import numpy as np
import pytest

import anguilla
from anguilla import _kernels, activation, body as bodymod, rod, simulation, taylor


def _drag_law(body):
    return simulation.taylor_drag_law(body)


def _random_state(n, rng):
    return (rng.normal(size=n) * 0.6, rng.normal(size=n) * 4.0, rng.normal() * 0.1,
            rng.normal() * 0.1, rng.normal(size=n - 1) * 20.0)


@pytest.mark.parametrize("kwargs", [dict(), dict(taper=0.6), dict(taper=0.5, circular=False, height=0.013),
                                    dict(n_links=3, damping=1e-5)])
def test_banded_accelerations_equal_literal_appendix_b(kwargs):
    rng = np.random.default_rng(42)
    body = bodymod.make_body(**{"n_links": 17, **kwargs})
    for _ in range(5):
        phi, phid, vx1, vy1, kappa = _random_state(body.n_links, rng)
        a = rod.accelerations(body, phi, phid, vx1, vy1, kappa, _drag_law(body))
        b = rod.accelerations_appendix_b(body, phi, phid, vx1, vy1, kappa, _drag_law(body))
        scale = np.max(np.abs(b[2]))
        np.testing.assert_allclose(a[2], b[2], rtol=0, atol=1e-11 * scale)
        assert abs(a[0] - b[0]) <= 1e-11 * max(1.0, abs(b[0])) * 1e3
        assert abs(a[1] - b[1]) <= 1e-11 * max(1.0, abs(b[1])) * 1e3


def test_augmented_solution_satisfies_the_equations_of_motion():
    # (29)-(31) with the constraint forces, and the differentiated constraints (28)
    rng = np.random.default_rng(1)
    body = bodymod.make_body(n_links=9, taper=0.3)
    phi, phid, vx1, vy1, kappa = _random_state(9, rng)
    h = body.h
    el, dm = rod.joint_moments(body, phi, phid, kappa)
    cx, cy = rod.constraint_rhs(h, phi, phid)
    wx, wy = rng.normal(size=9), rng.normal(size=9)
    ax, ay, aphi, f, g = rod.solve_augmented(body, phi, body.inertia, np.zeros(8), h * wx, h * wy,
                                             rod.moment_torques(el + dm), cx, cy)
    F = np.concatenate([[0], f, [0]])
    G = np.concatenate([[0], g, [0]])
    np.testing.assert_allclose(body.mass * ax, h * wx + F[1:] - F[:-1], atol=1e-12)  # (29)
    np.testing.assert_allclose(body.mass * ay, h * wy + G[1:] - G[:-1], atol=1e-12)  # (30)
    torque = rod.moment_torques(el + dm) + 0.5 * h * ((G[1:] + G[:-1]) * np.cos(phi)
                                                      - (F[1:] + F[:-1]) * np.sin(phi))
    np.testing.assert_allclose(body.inertia * aphi, torque, atol=1e-12 * np.abs(torque).max())  # (31)
    # second derivative of (28)
    c, s = np.cos(phi), np.sin(phi)
    lhs = np.diff(ax) + 0.5 * h * (s[:-1] * aphi[:-1] + s[1:] * aphi[1:])
    np.testing.assert_allclose(lhs, cx, atol=1e-12)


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
    ax, ay, aphi, _, _ = rod.solve_augmented(body, phi, w, off, rx, ry, rphi, cx, cy)
    band = np.zeros((3 * n - 2, 2 * _kernels.BANDS + 1))
    out = rphi.copy()
    ax1, ay1 = _kernels.reduced_solve(band, np.zeros(3 * n - 2), np.sin(phi), np.cos(phi), body.h,
                                      body.mass, w, off, rx, ry, out, cx, cy)
    np.testing.assert_allclose(out, aphi, rtol=1e-10, atol=1e-12 * np.abs(aphi).max())
    assert ax1 == pytest.approx(ax[0], rel=1e-10, abs=1e-12)
    assert ay1 == pytest.approx(ay[0], rel=1e-10, abs=1e-12)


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


# --- Sect. 4.2: conservation --------------------------------------------------------------------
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
    # dH/dt = R (anguilla.rod); with the accurate reference integrator the trapezoidal measure is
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


# --- swimming --------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def base_runs():
    return {dt: anguilla.simulate(t_end=6.0, dt=dt, output_interval=2e-3) for dt in (2e-3, 1e-3, 5e-4)}


def test_base_case_swims_forward_toward_minus_x(base_runs):
    res = base_runs[5e-4]
    assert 0.3 < res.mas < 0.6
    assert abs(abs(res.heading) - np.pi) < np.radians(20)  # head first, along -x (a few deg off)
    pred = taylor.predict(0.025, 0.2, 0.01, 0.4)
    assert res.mas < pred.n_body  # Sect. 4.3.2: below Taylor's curve


def test_mas_converges_at_second_order_in_dt(base_runs):
    m = [base_runs[dt].mas for dt in (2e-3, 1e-3, 5e-4)]
    order = np.log2(abs(m[0] - m[1]) / abs(m[1] - m[2]))
    assert 1.7 < order < 2.3
    assert abs(m[2] - m[1]) / 3 < 1e-3  # Richardson estimate of the default step's error


def test_mas_converges_in_n_links():
    mas = [anguilla.simulate(n_links=n, t_end=4.0).mas for n in (10, 20, 40)]
    assert abs(mas[2] - mas[1]) < abs(mas[1] - mas[0])


def test_zero_mean_curvature_swims_straight_and_turns_are_symmetric():
    def turning_rate(kbar):
        return anguilla.simulate(n_links=20, t_end=5.0, mean_curvature=kbar).turning_rate()

    straight = turning_rate(0.0)
    left, right = turning_rate(2.0), turning_rate(-2.0)
    assert abs(straight) < 1e-3
    assert left * right < 0 and abs(left) > 0.05
    assert abs(left + right) < 0.02 * abs(left)


def test_tapered_constant_activation_has_growing_curvature():
    body = bodymod.make_body(taper=0.5)
    ca = activation.sine_activation(0.02, body, variant="constant-activation")
    cc = activation.sine_activation(0.02, body, variant="constant-curvature")
    s = body.s_joints
    ratio = ca(s, 0.123) / cc(s, 0.123)
    np.testing.assert_allclose(ratio, 1 / (1 - 0.5 * s / 0.2), rtol=1e-12)


def test_intrinsic_sine_curvature_integrates_to_the_sine():
    act = activation.SineCurvature(0.03, 0.2)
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


# --- errors ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs,match", [
    (dict(n_links=1), r"n_links = 1 is out of range: allowed \[2, 100000\]"),
    (dict(length=0.0), r"length = 0\.0 is out of range"),
    (dict(youngs_modulus=-1.0), r"youngs_modulus = -1\.0"),
    (dict(density=float("nan")), r"density = nan must be finite"),
    (dict(taper=1.0), r"taper = 1\.0 is out of range: allowed \[0\.0, 1\.0\)"),
    (dict(damping=-1e-6), r"damping = -1e-06"),
    (dict(activation="sine"), r"activation = 'sine' is not one of"),
    (dict(amplitude=0.06), r"amplitude = 0\.06 is out of range: allowed \[0\.0, 0\.05\)"),
    (dict(dt=0.0), r"dt = 0\.0"),
    (dict(output_interval=0.1), r"output_interval = 0\.1 s must resolve the activation period"),
    (dict(n_links=10, fluid=lambda *a: (0, 0), dt=4e-4, output_interval=1e-3), r"must be a multiple of dt"),
    (dict(fluid=lambda *a: (0, 0)), r"a user force law \(fluid = callable\) runs with a fixed step"),
    (dict(dt=1e-3, rtol=1e-6), r"give one of them"),
    (dict(atol=1e-6), r"atol = 1e-06 is used only by the scipy methods"),
    (dict(max_step=1e-3), r"max_step = 0\.001 is an option of the locally error-controlled step"),
    (dict(method="RK45", dt=1e-3), r"dt = 0\.001 is the step of method = 'sbdf2'"),
    (dict(frequency=1e4, t_end=0.01), r"output_interval = 0\.001 s must resolve"),
    (dict(initial_state=5), r"initial_state = 5 must be a dict"),
    (dict(initial_state={"q": "abc"}), r"initial_state\['q'\] and \['v'\] must be arrays"),
    (dict(prescribed_shape="sine", method="RK45"), r"method = 'RK45' cannot be used with prescribed_shape"),
    (dict(prescribed_shape="sine", ends="periodic"), r"ends = 'periodic' cannot be used with prescribed_shape"),
    (dict(prescribed_shape="sine", softening=True), r"softening = True cannot be used with prescribed_shape"),
    (dict(prescribed_shape="sine", initial_state={"q": [0]}), r"with prescribed_shape it must be"),
    (dict(n_links=100000), r"n_links = 100000, t_end = 10\.0 s .* GiB of samples"),
    (dict(coarse_step=1e-3, dt=1e-3), r"coarse_step = 0\.001 is an option of the default"),
    (dict(coarse_step=1e-3, method="Radau"), r"coarse_step = 0\.001 is an option of method = 'sbdf2'"),
    (dict(method="euler"), r"method = 'euler'"),
    (dict(fluid="water"), r"fluid = 'water' must be True, False or a force law"),
    (dict(softening=True, method="RK45"), r"softening = True is supported with method = 'sbdf2'"),
    (dict(muscle_arm=0.0), r"muscle_arm = 0\.0"),
])
def test_invalid_input_raises_before_any_work(kwargs, match):
    # (n_links = 40.0 from a YAML file is an integer: accepted below)
    with pytest.raises(ValueError, match=match):
        anguilla.simulate(**kwargs)


def test_divergence_raises_simulation_error_with_partial_result():
    def exploding(x, y, vx, vy, phi, t):
        w = np.full_like(x, np.inf if t > 0.05 else 0.0)
        return w, w

    with pytest.raises(anguilla.SimulationError, match="non-finite") as err:
        anguilla.simulate(n_links=6, t_end=0.2, dt=5e-4, fluid=exploding)
    partial = err.value.result
    assert partial is not None and not partial.complete
    assert 0.04 < partial.t[-1] < 0.06


# --- Sect. 4.1: prescribed shapes -------------------------------------------------------------
def test_prescribed_profiles_have_the_requested_amplitude():
    from anguilla import prescribed

    for shape in prescribed.SHAPES:
        p = prescribed.Profile(shape, 0.03, 0.2)
        z = np.linspace(0, 0.2, 40001)
        phi, kappa = p(z)
        assert abs(np.mean(phi[:-1])) < 1e-9  # zero mean over a period: no net rotation
        y = np.concatenate([[0], np.cumsum(0.5 * (np.sin(phi[1:]) + np.sin(phi[:-1])) * np.diff(z))])
        assert 0.5 * np.ptp(y) == pytest.approx(0.03, rel=1e-6)
        # kappa is dPhi/dzeta (away from the square wave's jumps)
        dphi = np.gradient(phi, z)
        ok = np.abs(np.diff(kappa, prepend=kappa[0])) < 1e-9
        np.testing.assert_allclose(dphi[ok][5:-5], kappa[ok][5:-5], rtol=1e-4, atol=1e-3)
    sine = prescribed.Profile("sine", 0.03, 0.2)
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


# --- App. B.2: periodic ends reproduce the cnoidal travelling wave ---------------------------------
def test_periodic_rod_reproduces_the_cnoidal_wave_at_second_order():
    from anguilla import cnoidal, elliptic

    k, l, c = 0.5, 0.2, 0.2
    alpha = 4 * elliptic.ellipk(k) / l  # one wave per rod length, eq. (22)
    errors = []
    for n in (10, 20, 40):
        body = bodymod.make_body(n_links=n, length=l)
        st = cnoidal.travelling_wave_initial_data(body.s_nodes, k, alpha, c)  # eq. (57)
        q = np.concatenate([[st.x[0], st.y[0]], st.phi])
        v = np.concatenate([[st.x_t[0], st.y_t[0]], st.phi_t])
        res = anguilla.simulate(n_links=n, length=l, ends="periodic", fluid=False, damping=0.0,
                                activation=lambda s, t: np.zeros_like(s), t_end=0.05, rtol=1e-10,
                                atol=1e-13, initial_state={"q": q, "v": v})
        exact = np.array([cnoidal.tangent_angle(alpha * (body.s_nodes - c * t), k) for t in res.t])
        errors.append(np.abs(res.phi - exact).max())
        # the period vector is conserved (94)
        period = body.h * np.stack([np.cos(res.phi).sum(1), np.sin(res.phi).sum(1)], -1)
        assert np.ptp(period, axis=0).max() < 1e-9
    order = np.log2(errors[0] / errors[1]), np.log2(errors[1] / errors[2])
    assert all(1.7 < o < 2.6 for o in order), (errors, order)
    assert errors[-1] < 5e-4


def test_periodic_ends_need_a_uniform_rod():
    with pytest.raises(ValueError, match=r"ends = 'periodic' needs a uniform rod; taper = 0\.3"):
        anguilla.simulate(ends="periodic", taper=0.3)


# --- softening (42)/(59) --------------------------------------------------------------------------
def test_softening_effect_vanishes_with_refinement():
    diff = []
    for n in (10, 20):
        a = anguilla.simulate(n_links=n, t_end=6.0)
        b = anguilla.simulate(n_links=n, t_end=6.0, softening=True)
        diff.append(abs(b.mas - a.mas))
    assert diff[0] > 1e-3 and diff[1] < diff[0] / 4  # O(h^2) terms


def test_softening_that_destroys_the_stiffness_is_a_clear_error():
    with pytest.raises(anguilla.SimulationError, match="bending stiffness became <= 0"):
        anguilla.simulate(n_links=3, amplitude=0.045, t_end=0.1, softening=True)


def test_softened_moments_equal_the_muscle_model_route_of_eqs_41_42():
    # the simulator replaces EI -> EI (1 - h^2|kappa|/(4 alpha b)), kappa -> kappa/(1 - ...);
    # Appendix B with the moments of the link/muscle model (41)-(42) must give the same motion
    import dataclasses

    rng = np.random.default_rng(7)
    body = bodymod.make_body(n_links=10, taper=0.5, circular=False, height=0.012)
    alpha = 0.8
    soft = body.h**2 / (4 * alpha * body.b_joints)
    for _ in range(4):
        phi, phid, vx1, vy1, kappa = _random_state(10, rng)
        kappa = kappa * 0.5
        factor = 1 - soft * np.abs(kappa)
        assert np.all(factor > 0)
        softened = dataclasses.replace(body, EI=body.EI * factor)
        a = rod.accelerations(softened, phi, phid, vx1, vy1, kappa / factor, _drag_law(body))
        b = rod.accelerations_appendix_b(body, phi, phid, vx1, vy1, kappa, _drag_law(body),
                                         muscle_arm=alpha)
        np.testing.assert_allclose(a[2], b[2], rtol=0, atol=1e-10 * np.abs(b[2]).max())


def test_run_until_mas_has_converged():
    res = anguilla.simulate(n_links=20, t_end=30.0, until_converged=True, mas_tolerance=1e-3)
    assert res.t[-1] < 30.0
    k = res.samples_per_period
    vbar = res.period_speed()
    last3 = vbar[[-1, -1 - k, -1 - 2 * k]]
    assert np.ptp(last3) < 1e-3


def test_shapes_in_lab_and_mass_centre_frames():
    res = anguilla.simulate(n_links=16, t_end=1.0)
    lab = res.shapes([0.0, 0.5, 1.0])
    com = res.shapes([0.0, 0.5, 1.0], frame="com")
    assert lab.shape == (3, 17, 2)
    seg = np.linalg.norm(np.diff(lab, axis=1), axis=-1)
    np.testing.assert_allclose(seg, res.body.h, rtol=1e-12)  # inextensible
    mid = 0.5 * (com[:, 1:] + com[:, :-1])  # link midpoints, mass-weighted mean is the com
    np.testing.assert_allclose(np.einsum("tnk,n->tk", mid, res.body.mass) / res.body.total_mass, 0,
                               atol=1e-15)
    np.testing.assert_allclose(lab[:, 0], res.head[[0, 500, 1000]], atol=1e-15)


def test_two_wavelengths_per_body_length():
    body = bodymod.make_body()
    act2 = activation.sine_activation(0.012, body, wavelengths=2.0)
    s = np.linspace(0, 0.1, 11)
    np.testing.assert_allclose(act2(s, 0.0), act2(s + 0.1, 0.0), atol=1e-9)  # period l/2
    assert act2.wave_speed == pytest.approx(2.0 * 0.1)  # u = f l / w
    res = anguilla.simulate(amplitude=0.012, wavelengths=2.0, n_links=40, t_end=3.0)
    assert 0.1 < res.mas < 1.0


def test_alternative_speed_and_time_definitions():
    res = anguilla.simulate(n_links=20, t_end=6.0)
    assert res.time_to_reach(0.01) == res.time_to_mas
    assert res.time_to_reach(0.005) >= res.time_to_reach(0.01) >= res.time_to_reach(0.02)
    # along -x the speed is the path speed times the cosine of the heading offset
    along_x = res.period_speed_x()[-1]
    assert along_x == pytest.approx(res.mas * abs(np.cos(res.heading)), rel=1e-9)
    with pytest.raises(ValueError, match=r"band = 0\.0"):
        res.time_to_reach(0.0)


def test_compiled_right_hand_side_equals_the_numpy_accelerations():
    rng = np.random.default_rng(3)
    body = bodymod.make_body(n_links=13, taper=0.4)
    phi, phid, vx1, vy1, kappa = _random_state(13, rng)
    y = np.concatenate([[0.01, -0.02], phi, [vx1, vy1], phid])
    out = _kernels.rhs(body.h, body.mass, body.inertia, body.EI, body.delta, body.a_nodes, True,
                       1e3, 1e-3, 1.0, y, kappa, np.zeros_like(y))
    ax, ay, aphi = rod.accelerations(body, phi, phid, vx1, vy1, kappa, _drag_law(body))
    np.testing.assert_allclose(out[:15], y[15:], rtol=0, atol=0)
    scale = np.abs(aphi).max()
    np.testing.assert_allclose(out[17:], aphi, rtol=0, atol=1e-11 * scale)
    assert abs(out[15] - ax) < 1e-11 * max(1, abs(ax)) * 1e3 and abs(out[16] - ay) < 1e-11 * max(1, abs(ay)) * 1e3


def test_integral_floats_are_accepted_as_integers():
    assert anguilla.simulate(n_links=12.0, t_end=0.6).body.n_links == 12


def test_activation_and_fluid_protocols_are_chosen_by_type():
    from anguilla import fluid

    class Standing:  # the example of activation.Curvature's docstring
        frequency = 2.0

        def __call__(self, s, t):
            return 30.0 * np.sin(np.pi * s / 0.2) * np.sin(4 * np.pi * t)

        def prepare(self, s):
            s = np.asarray(s, float)
            shape = 30.0 * np.sin(np.pi * s / 0.2)
            return lambda t: (shape * np.sin(4 * np.pi * t), shape * 4 * np.pi * np.cos(4 * np.pi * t))

    assert isinstance(Standing(), activation.Curvature)
    assert isinstance(activation.sine_activation(0.02, bodymod.make_body()), activation.Curvature)
    res = anguilla.simulate(activation=Standing(), t_end=1.0, n_links=10)
    assert res.complete and np.all(np.isfinite(res.phi))
    law = simulation.taylor_drag_law(bodymod.make_body(n_links=10), normal_coefficient=1.2)
    assert isinstance(law, fluid.TaylorDrag) and law.constants == (1e3, 1e-3, 1.2)
    # the compiled path takes the constants from the model: C_N = 1.2 swims faster than 1.0
    faster = anguilla.simulate(n_links=10, t_end=3.0, normal_coefficient=1.2).mas
    assert faster > anguilla.simulate(n_links=10, t_end=3.0).mas
    with pytest.raises(ValueError, match=r"normal_coefficient = -1\.0 is out of range"):
        anguilla.simulate(normal_coefficient=-1.0)
