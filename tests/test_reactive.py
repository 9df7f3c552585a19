"""anguilla.reactive: Lighthill's reactive forces against exact limits and Lighthill's 1960 theory."""
import numpy as np
import pytest

from anguilla.fluids import reactive

L = 0.2


def _straight(t, a_lateral=0.0, a_axial=0.0, n=41):
    s = np.linspace(0, L, n)
    x = s[None, :] + 0.5 * a_axial * t[:, None] ** 2
    y = np.zeros_like(x) + 0.5 * a_lateral * t[:, None] ** 2
    return x, y


def test_added_mass_of_a_circular_section():
    assert reactive.added_mass(0.01) == pytest.approx(1e3 * np.pi * 1e-4)
    assert reactive.added_mass([0.01, 0.0], coefficient=0.5)[1] == 0.0
    with pytest.raises(ValueError, match="radius = -0.01"):
        reactive.added_mass(-0.01)


def test_a_rigid_rod_pushed_sideways_feels_its_added_mass_and_pushed_along_its_axis_none():
    t = np.linspace(0, 0.1, 11)
    m = reactive.added_mass(0.01)
    side = reactive.lighthill_forces(t, *_straight(t, a_lateral=2.0), m)
    # F = -(integral m_a ds) a, exactly (the motion is quadratic in t)
    np.testing.assert_allclose(side.force[:, 1], -m * L * 2.0, rtol=1e-12)
    # and Lighthill's tail term: the momentum flux Q(l) = -1/2 m_a w^2 tau shed at the tail, w = 2 t
    np.testing.assert_allclose(side.force[:, 0], -0.5 * m * (2.0 * t) ** 2, rtol=1e-9, atol=1e-18)
    np.testing.assert_allclose(side.force_distributed, side.force, rtol=1e-9, atol=1e-15)
    axial = reactive.lighthill_forces(t, *_straight(t, a_axial=2.0), m)
    np.testing.assert_allclose(axial.force, 0.0, atol=1e-15)


@pytest.mark.parametrize("U_over_V", [0.3, 0.7])
def test_small_amplitude_wave_gives_lighthills_1960_thrust_and_efficiency(U_over_V):
    # body swimming toward -x at U with a wave h = A(x) sin(k x - omega t) running to the tail;
    # added mass growing from zero at the head, so that only the tail sheds momentum
    A_tail, lam, f = 1e-3, 0.1, 2.0
    k, omega = 2 * np.pi / lam, 2 * np.pi * f
    V = omega / k
    U = U_over_V * V
    xb = np.linspace(0, L, 801)
    t = np.arange(0, 2.0 + 1e-12, 1 / (400 * f))                  # four periods, 400 samples each
    T, X = np.meshgrid(t, xb, indexing="ij")
    A = A_tail * (0.3 + 0.7 * X / L)
    h = A * np.sin(k * X - omega * T)
    m0 = reactive.added_mass(0.01)
    forces = reactive.lighthill_forces(t, -U * T + X, h, m0 * xb / L)
    inner = slice(100, 100 + 2 * 400)                              # two whole periods inside
    thrust = -forces.force[inner, 0].mean()
    # Lighthill (1960) at the tail: h_t = -omega A sin', h_x = k A cos' + A' sin'
    ht2 = 0.5 * (omega * A_tail) ** 2
    hx2 = 0.5 * ((k * A_tail) ** 2 + (0.7 * A_tail / L) ** 2)
    expected = 0.5 * m0 * (ht2 - U**2 * hx2)
    # the 1971 formula is exact; 1960's drops terms of relative size (k A)^2 = 4e-3 (measured 1.3e-3)
    assert thrust == pytest.approx(expected, rel=5e-3)
    # efficiency: thrust power over thrust power plus the energy left in the wake, (1 + U/V)/2
    efficiency = thrust * U / (thrust * U + forces.power_to_fluid[inner].mean())
    # (1 + U/V)/2 holds for h_x = -h_t / V at the tail; the growing envelope adds A'/(k A) ~ 0.06
    # to h_x, so the exact value differs by ~(A'/(k A))^2 (measured 3.5e-3)
    assert efficiency == pytest.approx((1 + U_over_V) / 2, rel=1e-2)
    # the distributed force f(s, t) integrates to Lighthill's total (finite differences in s)
    np.testing.assert_allclose(forces.force_distributed[inner], forces.force[inner],
                               atol=1e-3 * np.abs(forces.force[inner]).max())


def test_bad_midlines_are_clear_errors():
    t = np.linspace(0, 0.1, 11)
    x, y = _straight(t)
    with pytest.raises(ValueError, match="one row per time"):
        reactive.lighthill_forces(t[:-1], x, y, 0.3)
    with pytest.raises(ValueError, match="uniformly spaced"):
        reactive.lighthill_forces(t ** 2, x, y, 0.3)
    with pytest.raises(ValueError, match="mass_per_length = -1.0"):
        reactive.lighthill_forces(t, x, y, -1.0)
    with pytest.raises(ValueError, match=r"mass_per_length must be one number or one per point \(41\)"):
        reactive.lighthill_forces(t, x, y, np.ones(40))
    with pytest.raises(ValueError, match=r"mass_per_length must be one number or one per point"):
        reactive.lighthill_forces(t, x, y, np.ones((2, 41)))
    x2 = x.copy()
    x2[:, 5] = x2[:, 4]
    with pytest.raises(ValueError, match="points 4 and 5 coincide"):
        reactive.lighthill_forces(t, x2, y, 0.3)


def test_reactive_forces_on_a_simulated_midline():
    import anguilla

    res = anguilla.simulate(n_links=40, t_end=2.0)
    forces = res.reactive_forces()
    inner = slice(1, -1)
    assert forces.force.shape == (res.samples_per_period + 2, 2)
    assert np.all(np.isfinite(forces.force)) and np.all(np.isfinite(forces.power_to_fluid))
    # the two routes to the total force (Lighthill's -dP/dt + Q(l); the density's integral plus the
    # head's point force Q(0)) differ by the s-discretisation, O(h^2)
    np.testing.assert_allclose(forces.force_distributed[inner], forces.force[inner],
                               atol=1e-2 * np.abs(forces.force[inner]).max())
    # the paper's rod is blunt (m_a(0) = m_a(l)): the head's point force is not negligible
    assert np.abs(forces.head_force).max() > 0.05 * np.abs(forces.force).max()
    # the wave sheds energy into the wake on average
    assert forces.power_to_fluid[inner].mean() > 0
    with pytest.raises(ValueError, match="periods = 9 is out of range"):
        res.reactive_forces(periods=9)
    # given tail first, the tail's flux would be taken at the head (the thrust changed sign): refused
    sl = res.last_periods(1, margin=1)
    pts = res.shapes(res.t[sl])
    m = reactive.added_mass(np.full(41, 0.01), 1.0e3)
    with pytest.raises(ValueError, match=r"the body wave travels from the last point to the first"):
        reactive.lighthill_forces(res.t[sl], pts[:, ::-1, 0], pts[:, ::-1, 1], m)
    # times as Unix timestamps of the same uniform sampling give the same forces
    shifted = reactive.lighthill_forces(res.t[sl] + 1.7e9, pts[:, :, 0], pts[:, :, 1], m)
    same = reactive.lighthill_forces(res.t[sl], pts[:, :, 0], pts[:, :, 1], m)
    np.testing.assert_allclose(shifted.force, same.force, rtol=1e-4, atol=1e-4 * np.abs(same.force).max())


# --- the link model of the coupled dynamics --------------------------------------------------
from anguilla.rod import body as bodymod  # noqa: E402
from anguilla.rod import mechanics  # noqa: E402
from helpers import rod_state  # noqa: E402


def test_links_feel_the_added_mass_sideways_and_none_along_the_axis():
    # a straight rod at rest, turned by 0.3 rad, pushed by a uniform force per length normal to
    # it, then along it: every link accelerates as m + m_a l sideways and as m alone axially
    body = bodymod.make_body(n_links=12)
    links = reactive.LinkModel.for_body(body)
    phi = np.full(12, 0.3)
    n, tau = np.array([-np.sin(0.3), np.cos(0.3)]), np.array([np.cos(0.3), np.sin(0.3)])
    for direction, mass in ((n, body.total_mass + links.normal_mass.sum()), (tau, body.total_mass)):
        force = 0.5  # N in all

        def push(x, y, vx, vy, ph, t, d=direction):
            return np.full(12, force * d[0] / body.length), np.full(12, force * d[1] / body.length)

        ax, ay, aphi = mechanics.accelerations(body, phi, np.zeros(12), 0.0, 0.0, np.zeros(11), push,
                                               added_mass=links.mass_per_length)
        np.testing.assert_allclose([ax, ay], force / mass * direction, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(aphi, 0.0, atol=1e-9)


def test_the_links_take_no_momentum_flux_at_the_head_for_any_head_mass():
    # Lighthill (1971): Q_0 = 0 at the head joint whatever m_a(0) -- the links' total force is the
    # tail's flux and the change of the fluid momentum; the head link's force includes the head's
    # point force (strip density Q_1 - Q(0) plus Q(0))
    body = bodymod.make_body(n_links=8)
    rng = np.random.default_rng(7)
    phi, phid, vx1, vy1, _ = rod_state(8, rng)
    vx, vy = mechanics.velocities(body.h, vx1, vy1, phi, phid)
    links = reactive.LinkModel.for_body(body)
    assert links.mass_per_length[0] > 0  # the paper's uniform rod: a blunt head
    fx, fy, _ = links.forces(phi, phid, vx, vy)
    qx, qy, _, _, _ = links._fluxes(phi, phid, vx, vy)
    assert qx[0] == 0.0 and qy[0] == 0.0 and (qx[-1], qy[-1]) == links.end_flux(phi, phid, vx, vy)
    # the velocity terms m_a h omega (u n + w tau) of each link, and the fluxes' differences
    c, s_ = np.cos(phi), np.sin(phi)
    u, w = vx * c + vy * s_, -vx * s_ + vy * c
    velocity_terms = links.mass_per_length * body.h * phid * (u * -s_ + w * c)
    assert fx.sum() == pytest.approx(velocity_terms.sum() + qx[-1], rel=1e-12)


def test_steady_translation_feels_only_the_tails_momentum_flux():
    # a straight body translating steadily: the fluid momentum beside it is constant, so the force
    # is the momentum shed at the tail alone (slender-body theory's trailing-edge flux)
    body = bodymod.make_body(n_links=8)
    links = reactive.LinkModel.for_body(body)
    phi, rest = np.full(8, 0.2), np.zeros(8)
    for v in ((0.0, 0.3), (0.2, 0.1)):  # sideways, oblique
        fx, fy, torque = links.forces(phi, rest, np.full(8, v[0]), np.full(8, v[1]))
        assert (fx.sum(), fy.sum()) == pytest.approx(links.end_flux(phi, rest, np.full(8, v[0]), np.full(8, v[1])))


def test_link_forces_deliver_the_fluid_energy_and_the_wake_flux_exactly():
    # on any state and accelerations: the reactive forces' power on the rod (added-inertia terms
    # included) is -dT/dt + [1/2 m_a u w^2]_head^tail, to round-off (the discrete identity)
    rng = np.random.default_rng(3)
    body = bodymod.make_body(n_links=9, taper=0.5)
    links = reactive.LinkModel.for_body(body)
    phi, phid, vx1, vy1, _ = rod_state(9, rng)
    vx, vy = mechanics.velocities(body.h, vx1, vy1, phi, phid)
    ax, ay, aphi = rng.normal(size=9), rng.normal(size=9), rng.normal(size=9) * 30
    c, s = np.cos(phi), np.sin(phi)
    fx, fy, torque = links.forces(phi, phid, vx, vy)
    an = -ax * s + ay * c
    fx, fy = fx - links.normal_mass * an * -s, fy - links.normal_mass * an * c
    torque = torque - links.rotary_inertia * aphi
    power = np.sum(fx * vx + fy * vy + torque * phid)
    u, w = vx * c + vy * s, -vx * s + vy * c
    dT = np.sum(links.normal_mass * w * (an - phid * u) + links.rotary_inertia * phid * aphi)
    assert power == pytest.approx(-dT + links.wake_power(phi, phid, vx, vy), rel=1e-12, abs=1e-15)


@pytest.mark.parametrize("U_over_V", [0.3, 0.5, 0.7])
def test_link_model_gives_lighthills_1960_thrust_and_efficiency(U_over_V):
    # the same wave as above on 200 rigid links: the link model's total force (explicit terms
    # plus the added-inertia force -m_a h (a . n) n) averages to Lighthill's tail thrust, and the
    # energy it sheds into the wake (the mean of -P_wake; dT/dt averages to zero over a period)
    # gives his efficiency (1 + U/V)/2
    A_tail, lam, f, n_links = 1e-3, 0.1, 2.0, 200
    k, omega = 2 * np.pi / lam, 2 * np.pi * f
    U = U_over_V * omega / k
    s = np.linspace(0, L, n_links + 1)
    A = A_tail * (0.3 + 0.7 * s / L)
    mid = 0.5 * (s[1:] + s[:-1])
    m0 = reactive.added_mass(0.01)
    links = reactive.LinkModel(m0 * mid / L, L / n_links)
    thrust, shed = [], []
    for t in np.arange(0, 0.5, 1 / (200 * f)):  # one whole period
        phase = k * s - omega * t
        X, Y = s - U * t, A * np.sin(phase)
        VX, VY = np.full_like(s, -U), -omega * A * np.cos(phase)
        AY = -omega**2 * A * np.sin(phase)
        dX, dY, dVX, dVY = np.diff(X), np.diff(Y), np.diff(VX), np.diff(VY)
        phi = np.arctan2(dY, dX)
        phid = (dX * dVY - dY * dVX) / (dX**2 + dY**2)
        vx, vy, ay = 0.5 * (VX[1:] + VX[:-1]), 0.5 * (VY[1:] + VY[:-1]), 0.5 * (AY[1:] + AY[:-1])
        fx, fy, _ = links.forces(phi, phid, vx, vy)
        an = ay * np.cos(phi)  # a . n, a = (0, ay)
        thrust.append(-np.sum(fx - links.normal_mass * an * -np.sin(phi)))
        shed.append(-links.wake_power(phi, phid, vx, vy))
    ht2 = 0.5 * (omega * A_tail) ** 2
    hx2 = 0.5 * ((k * A_tail) ** 2 + (0.7 * A_tail / L) ** 2)
    expected = 0.5 * m0 * (ht2 - U**2 * hx2)
    assert np.mean(thrust) == pytest.approx(expected, rel=1e-2)  # measured 0.2-3.5e-3 (N = 200)
    useful = np.mean(thrust) * U
    # the growing envelope adds A'/(k A) ~ 0.06 to h_x: ~(A'/(k A))^2 from (1 + U/V)/2, as above
    # (measured 1.1-2.6e-3)
    assert useful / (useful + np.mean(shed)) == pytest.approx((1 + U_over_V) / 2, rel=1e-2)


def _link_force_discrepancy(n_links):
    """rms difference (relative) between the links' total reactive force and Lighthill's formulas."""
    import anguilla

    # the collection's accurate scheme: the comparison is of two discretisations in s, not of time errors
    res = anguilla.simulate(n_links=n_links, t_end=2.0, output_interval=5e-4, hydrodynamics="resistive+reactive",
                            scheme="extrapolated")
    links = res.reactive
    sl = res.last_periods(1, margin=1)
    t, phi, phid = res.t[sl], res.phi[sl], res.phid[sl]
    vx, vy = mechanics.velocities(res.body.h, res.vx1[sl], res.vy1[sl], phi, phid)
    mine = links.total_force(t, phi, phid, vx, vy)
    theirs = res.reactive_forces(periods=1).force
    inner = slice(2, -2)  # away from the one-sided differences at the window's ends
    return np.sqrt(np.mean((mine[inner] - theirs[inner]) ** 2)) / np.sqrt(np.mean(theirs[inner] ** 2))


def test_link_forces_sum_to_lighthills_integral_formula_on_a_swimming_midline():
    # a large-amplitude swimmer (the base case with both fluid models): the total reactive force
    # of the links, -d/dt (fluid momentum) + [Q] at the ends, against the independent evaluation
    # of Lighthill's (1971) formulas on its midline points (finite differences in s and t): the
    # two discretisations of one theory converge to each other at second order in h
    coarse, fine = _link_force_discrepancy(40), _link_force_discrepancy(80)
    assert coarse < 0.03 and fine < coarse / 3  # measured 2.1 % and 0.43 %


# --- Lighthill's total force with m_a(0) != 0, against an exact midline ---------------------------

def _sliding_sine(n_points, per_period, B=0.025, l=0.2, u=0.4, U=0.186):
    """The paper's intrinsic sine y = B sin(2 pi X / lam) (arc length l per wave), its material
    points sliding along it at u while it moves along x at V_c = u lam / l - U: the body swims at
    -U on average. Positions from an independent arc-length parametrisation (fine quadrature);
    tangent angle psi exact. Returns t, s, x, y, psi (at the points), V_c."""
    from scipy.integrate import cumulative_simpson
    from scipy.interpolate import CubicSpline
    from scipy.optimize import brentq

    def arc(lam, X):
        return cumulative_simpson(np.sqrt(1 + (B * 2 * np.pi / lam * np.cos(2 * np.pi * X / lam)) ** 2),
                                  x=X, initial=0)

    lam = brentq(lambda L_: arc(L_, np.linspace(0, L_, 20001))[-1] - l, 0.5 * l, l)
    X = np.linspace(0, lam, 200001)
    x_of_zeta = CubicSpline(arc(lam, X), X)
    k = 2 * np.pi / lam
    period = l / u
    t = np.arange(per_period + 1) * (period / per_period)
    s = np.linspace(0, l, n_points)
    wraps, zeta = np.divmod(s[None, :] - u * t[:, None], l)
    Xv = x_of_zeta(zeta) + wraps * lam
    Vc = u * lam / l - U
    return t, s, Xv + Vc * t[:, None], B * np.sin(k * Xv), np.arctan(B * k * np.cos(k * Xv)), Vc


def _tail_reference(psi, Vc, m_tail, u=0.4):
    """Exact mean of Lighthill's total force (the tail's flux Q(l); the fluid momentum is periodic)
    and of the power to the fluid, -1/2 m_a u w^2 at the tail, from the exact tail velocity."""
    ut, w = -u + Vc * np.cos(psi), -Vc * np.sin(psi)
    tau = np.stack([np.cos(psi), np.sin(psi)], -1)
    n = np.stack([-np.sin(psi), np.cos(psi)], -1)
    Q = m_tail * ((ut * w)[:, None] * n - 0.5 * (w * w)[:, None] * tau)
    return Q[:-1].mean(axis=0), float(np.mean(-0.5 * m_tail * ut[:-1] * w[:-1] ** 2))


@pytest.mark.parametrize("taper", [0.0, 0.6])
def test_lighthills_thrust_power_and_efficiency_with_a_blunt_head(taper):
    # m_a(0) != 0 (the paper's uniform rod, and a tapered one): the default is Lighthill's formula
    U = 0.186
    errors = []
    for n_points, per_period in ((101, 200), (201, 400)):
        t, s, x, y, psi, Vc = _sliding_sine(n_points, per_period)
        m = reactive.added_mass(0.01 * (1 - taper * s / L))
        f = reactive.lighthill_forces(t, x, y, m)
        F_ref, P_ref = _tail_reference(psi[:, -1], Vc, m[-1])
        F, P = f.force[:-1].mean(axis=0), f.power_to_fluid[:-1].mean()  # one whole period
        errors.append((abs(F[0] / F_ref[0] - 1), abs(P / P_ref - 1)))
        thrust, thrust_ref = -F[0], -F_ref[0]  # swimming toward -x
        assert abs(F[1]) < 1e-3 * thrust_ref  # no mean side force
    # Lighthill's efficiency U T / (U T + P) (0.750 here, with or without taper)
    assert abs(U * thrust / (U * thrust + P) - U * thrust_ref / (U * thrust_ref + P_ref)) < 5e-3
    if taper == 0.0:  # the uniform rod: 4.612e-3 N and 2.853e-4 W, as an independent code gave
        assert thrust_ref == pytest.approx(4.612e-3, rel=2e-4) and P_ref == pytest.approx(2.853e-4, rel=2e-4)
    # finite differences in t and s converge to the exact reference at second order (the power of
    # the tapered rod is the slowest: 4.2 %, then 1.1 %)
    assert max(errors[1]) < 1.5e-2 and errors[1][0] < errors[0][0] / 3 and errors[1][1] < errors[0][1] / 3


def test_the_head_as_a_second_trailing_edge_is_wrong():
    # the error an earlier default made: total force Q(l) - Q(0) - dP/dt. On the uniform rod the
    # head's flux has the tail's mean, so the "thrust" vanishes, against Lighthill's 4.6 mN
    t, s, x, y, psi, Vc = _sliding_sine(201, 400)
    f = reactive.lighthill_forces(t, x, y, reactive.added_mass(0.01))
    wrong = (f.force - f.head_force)[:-1].mean(axis=0)
    right = f.force[:-1].mean(axis=0)
    assert abs(wrong[0]) < 1e-3 * abs(right[0]) and -right[0] > 4.5e-3


def test_the_link_model_refuses_what_is_no_link():
    with pytest.raises(ValueError, match=r"h = -0\.01 is out of range"):
        reactive.LinkModel(np.ones(5), h=-0.01)
    with pytest.raises(ValueError, match=r"mass_per_length = 'abc' must be a real number"):
        reactive.LinkModel("abc", h=0.01)
    with pytest.raises(ValueError, match=r"mass_per_length = -1\.0 \(element \(0,\)\) is not allowed"):
        reactive.LinkModel(-np.ones(5), h=0.01)
