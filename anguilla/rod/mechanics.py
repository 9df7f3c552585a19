"""Mechanics of the discretised rod: kinematics, moments, accelerations, energy (Sect. 3.1, App. B).

State. Like Appendix B we integrate the reduced coordinates q = (x1, y1, phi_1..phi_N) -- the
midpoint of link 1 and the link angles -- and their rates v; the other midpoints follow from the
discrete constraints (28), x_{i+1} - x_i = (h/2)(cos phi_i + cos phi_{i+1}) (eqs. 69-72), which
therefore hold to round-off.

Accelerations. Appendix B eliminates the contact forces into a dense N x N system (86). We solve
instead the *augmented* system of (29)-(31) together with the differentiated constraints (28),
with unknowns (xdd_i, ydd_i, phidd_i, f_i, g_i) ordered link by link: it is banded (5 sub- and
super-diagonals), so the cost is O(N) rather than O(N^3). ``tests/test_mechanics.py`` shows that both
give the same accelerations to round-off on random states (taper, ellipse). The dense literal
Appendix-B version, :func:`accelerations_appendix_b`, is kept as the reference and as the
baseline of the benchmark.

Joint moments (32): M_i = EI_i [(phi_{i+1} - phi_i)/h - kappa_i] + delta_i (phid_{i+1} - phid_i)/h
for joints i = 1..N-1 (at s = i h), M_0 = M_N = 0 (free ends, 33). The elastic and damping parts
are linear in phi and phid with constant tridiagonal matrices K and D (``stiffness_matrices``),
which the time integrator treats implicitly.

Energy. We use H = 1/2 sum [J phid^2 + m |rd|^2] + 1/2 sum_joints h EI (dphi/h - kappa)^2, whose
rate is R = drag power - sum delta (dphid)^2 / h - sum h EI (dphi/h - kappa) kappa_t; it
equals the paper's (34)-(35)/(55) when delta = 0 (the paper puts the whole moment, damping
included, into H, which makes R depend on the accelerations). All SI.
"""
from __future__ import annotations

import numpy as np
from scipy import linalg

BANDS = 5  # sub- and super-diagonals of the augmented system


# ---------------------------------------------------------------------------------------------
# kinematics (69)-(72)
# ---------------------------------------------------------------------------------------------
def _chain(start, steps):
    """start + the cumulative sums of steps along the last axis, starting with start itself."""
    start = np.asarray(start, float)[..., None]
    return np.concatenate([start, start + np.cumsum(steps, axis=-1)], axis=-1)


def positions(h, x1, y1, phi):
    """Midpoints (x_i, y_i) of all links from link 1's midpoint and the angles (69)-(72).

    Works on one state (phi of shape (N,)) or a time series (shape (T, N), x1 of shape (T,)).
    """
    c, s = np.cos(phi), np.sin(phi)
    return (_chain(x1, 0.5 * h * (c[..., :-1] + c[..., 1:])),
            _chain(y1, 0.5 * h * (s[..., :-1] + s[..., 1:])))


def velocities(h, vx1, vy1, phi, phid):
    """Midpoint velocities from link 1's and the angular rates (time derivative of 69-72)."""
    wx = -np.sin(phi) * phid
    wy = np.cos(phi) * phid
    return (_chain(vx1, 0.5 * h * (wx[..., :-1] + wx[..., 1:])),
            _chain(vy1, 0.5 * h * (wy[..., :-1] + wy[..., 1:])))


def centripetal(h, phi, phid):
    """The part of the midpoint accelerations that does not involve phidd (from 69-72)."""
    c, s = np.cos(phi), np.sin(phi)
    w2 = phid * phid
    ax = np.zeros(phi.shape)
    ay = np.zeros(phi.shape)
    ax[1:] = np.cumsum(-0.5 * h * (c[:-1] * w2[:-1] + c[1:] * w2[1:]))
    ay[1:] = np.cumsum(-0.5 * h * (s[:-1] * w2[:-1] + s[1:] * w2[1:]))
    return ax, ay


# ---------------------------------------------------------------------------------------------
# moments (32)-(33)
# ---------------------------------------------------------------------------------------------
def joint_moments(body, phi, phid, kappa):
    """M_i, i = 1..N-1, eq. (32) (elastic and damping parts returned separately)."""
    h = body.h
    elastic = body.EI * (np.diff(phi) / h - kappa)
    damping = body.delta * np.diff(phid) / h
    return elastic, damping


def moment_torques(moments):
    """M_i - M_{i-1} on each link, with M_0 = M_N = 0 (33)."""
    out = np.zeros(moments.shape[:-1] + (moments.shape[-1] + 1,))
    out[..., :-1] += moments
    out[..., 1:] -= moments
    return out


def stiffness_matrices(body):
    """Tridiagonal K and D with M_i - M_{i-1} = -(K phi)_i - (D phid)_i + (kappa terms)_i.

    Returned as (diagonal, off-diagonal) pairs: K_ii = (EI_{i-1} + EI_i)/h, K_{i,i+1} = -EI_i/h
    (EI_0 = EI_N = 0), and the same for D with delta.
    """
    h = body.h

    def tri(c):
        diag = np.zeros(body.n_links)
        diag[:-1] += c / h
        diag[1:] += c / h
        return diag, -c / h

    return tri(body.EI), tri(body.delta)


def kappa_torques(body, kappa):
    """The kappa part of M_i - M_{i-1}: -EI_i kappa_i + EI_{i-1} kappa_{i-1}."""
    return moment_torques(-body.EI * kappa)


# ---------------------------------------------------------------------------------------------
# the augmented banded system
# ---------------------------------------------------------------------------------------------
def _index(n):
    """Positions of the unknowns (xdd, ydd, phidd, f, g) of each link in the augmented vector."""
    base = 5 * np.arange(n)
    return base, base + 1, base + 2, base[:-1] + 3, base[:-1] + 4


def solve_augmented(body, phi, w_diag, w_off, rx, ry, rphi, cx, cy, added_mass=None):
    """Solve the banded system of (29)-(31) + differentiated (28) for accelerations and forces.

    Rows, for each link i: m_i a_x,i - f_i + f_{i-1} = rx_i; m_i a_y,i - g_i + g_{i-1} = ry_i;
    (W phidd)_i + (h/2) sin(phi_i)(f_i + f_{i-1}) - (h/2) cos(phi_i)(g_i + g_{i-1}) = rphi_i, with
    W the tridiagonal (w_diag, w_off) (= diag(J) for plain accelerations); for each joint i:
    a_x,i+1 - a_x,i + (h/2)(sin phi_i phidd_i + sin phi_{i+1} phidd_{i+1}) = cx_i and
    a_y,i+1 - a_y,i - (h/2)(cos phi_i phidd_i + cos phi_{i+1} phidd_{i+1}) = cy_i.

    With ``added_mass`` (m_a, kg/m along each link's normal, (N,): a forcing's, e.g. the reactive
    model's, anguilla.fluids.forcing) each link's translational mass becomes m_i I + m_a h n_i n_i^T
    (added mass along its normal only) and W gains the added rotary inertia m_a h^3 / 12: the
    forcing's acceleration terms, inside the solve. The 2 x 2 block of a link couples its
    neighbouring unknowns (x, y), so the band is unchanged.

    Returns ax, ay, aphi (N each) and f, g (N-1 each).
    """
    n = body.n_links
    h = body.h
    size = 5 * n - 2
    ab = np.zeros((2 * BANDS + 1, size))
    ix, iy, ip, jf, jg = _index(n)

    def put(rows, cols, vals):
        ab[BANDS + rows - cols, cols] = vals

    hs, hc = 0.5 * h * np.sin(phi), 0.5 * h * np.cos(phi)
    m = body.mass
    if added_mass is None:
        put(ix, ix, m)
        put(iy, iy, m)
    else:
        # n = (-sin, cos): n n^T = [[sin^2, -sin cos], [-sin cos, cos^2]]
        mn = added_mass * h
        sn, cs = np.sin(phi), np.cos(phi)
        put(ix, ix, m + mn * sn * sn)
        put(iy, iy, m + mn * cs * cs)
        put(ix, iy, -mn * sn * cs)
        put(iy, ix, -mn * sn * cs)
        w_diag = w_diag + added_mass * h**3 / 12.0
    put(ip, ip, w_diag)
    put(ip[:-1], ip[1:], w_off)
    put(ip[1:], ip[:-1], w_off)
    # force terms in the momentum rows: -f_i on link i, +f_i on link i+1
    put(ix[:-1], jf, -1.0)
    put(ix[1:], jf, 1.0)
    put(iy[:-1], jg, -1.0)
    put(iy[1:], jg, 1.0)
    # force terms in the moment rows (31)
    put(ip[:-1], jf, hs[:-1])
    put(ip[1:], jf, hs[1:])
    put(ip[:-1], jg, -hc[:-1])
    put(ip[1:], jg, -hc[1:])
    # constraint rows (symmetric to the above)
    put(jf, ix[:-1], -1.0)
    put(jf, ix[1:], 1.0)
    put(jg, iy[:-1], -1.0)
    put(jg, iy[1:], 1.0)
    put(jf, ip[:-1], hs[:-1])
    put(jf, ip[1:], hs[1:])
    put(jg, ip[:-1], -hc[:-1])
    put(jg, ip[1:], -hc[1:])
    rhs = np.empty(size)
    rhs[ix], rhs[iy], rhs[ip], rhs[jf], rhs[jg] = rx, ry, rphi, cx, cy
    sol = linalg.solve_banded((BANDS, BANDS), ab, rhs, overwrite_ab=True, overwrite_b=True,
                              check_finite=False)
    return sol[ix], sol[iy], sol[ip], sol[jf], sol[jg]


def constraint_rhs(h, phi, phid):
    """Right-hand side of the differentiated constraints (28): the phid^2 terms."""
    c, s = np.cos(phi), np.sin(phi)
    w2 = phid * phid
    return (-0.5 * h * (c[:-1] * w2[:-1] + c[1:] * w2[1:]),
            -0.5 * h * (s[:-1] * w2[:-1] + s[1:] * w2[1:]))


def body_forces(body, phi, phid, vx1, vy1, body_force, t):
    """Midpoint velocities and the body force per unit length (Wx, Wy) on each link (N/m)."""
    vx, vy = velocities(body.h, vx1, vy1, phi, phid)
    if body_force is None:
        return vx, vy, np.zeros(body.n_links), np.zeros(body.n_links)
    x, y = positions(body.h, 0.0, 0.0, phi)
    wx, wy = body_force(x, y, vx, vy, phi, t)
    return vx, vy, wx, wy


def accelerations(body, phi, phid, vx1, vy1, kappa, body_force=None, t=0.0, link_forces=None, added_mass=None):
    """(x1dd, y1dd, phidd) of the free rod, from the banded augmented system.

    Parameters
    ----------
    body : anguilla.rod.body.Body
    phi, phid : ndarray (N,)
        Link angles and rates.
    vx1, vy1 : float
        Velocity of link 1's midpoint.
    kappa : ndarray (N-1,)
        Preferred curvature at the joints.
    body_force : callable, optional
        ``body_force(x, y, vx, vy, phi, t)`` -> (Wx, Wy) per unit length at the midpoints (N/m);
        positions are passed relative to link 1 (the paper's form, Sect. 3.3).
    link_forces : (fx, fy, torque), optional
        External forces (N) and torques about the midpoints (N m) on each link, (N,) each: the
        forcings' (anguilla.fluids.forcing), added to the body force.
    added_mass : ndarray (N,), optional
        Added mass per length along each link's normal (kg/m), inside the solve
        (:func:`solve_augmented`): a forcing's acceleration terms (the reactive model's, beyond the paper).
    """
    h = body.h
    vx, vy, wx, wy = body_forces(body, phi, phid, vx1, vy1, body_force, t)
    el, dm = joint_moments(body, phi, phid, kappa)
    cx, cy = constraint_rhs(h, phi, phid)
    rx, ry, rphi = h * wx, h * wy, moment_torques(el + dm)
    if link_forces is not None:
        fx, fy, torque = link_forces
        rx, ry, rphi = rx + fx, ry + fy, rphi + torque
    ax, ay, aphi, _, _ = solve_augmented(body, phi, body.inertia, np.zeros(body.n_links - 1),
                                         rx, ry, rphi, cx, cy, added_mass=added_mass)
    return ax[0], ay[0], aphi


def accelerations_appendix_b(body, phi, phid, vx1, vy1, kappa, body_force=None, t=0.0,
                             muscle_arm=None):
    """The same accelerations by the literal dense Appendix-B formulation (73)-(89).

    Kept as the reference for :func:`accelerations` and as the benchmark's baseline. Note that
    eqs. (82)-(83), (86) are written here exactly as printed, with A (80) the tridiagonal
    matrix of 1/m, A+ (81) its inverse padded with a zero row and column, H (85) and G (87)
    the bidiagonal averaging matrices and W~ (84) the differences of h W / m.

    With ``muscle_arm`` = alpha the joint moments come instead from the link/muscle model
    (41)-(42) *with* its softening terms: spring constant nu from EI = 2 nu w^2 (w = alpha b),
    muscle forces f_R - f_L = 2 nu w kappa and, for non-overlapping left/right activity (58),
    f_R + f_L = |f_R - f_L| -- an independent route to the softened moments of the simulator.
    """
    n = body.n_links
    h = body.h
    m = body.mass
    c, s = np.cos(phi), np.sin(phi)
    _, _, wx, wy = body_forces(body, phi, phid, vx1, vy1, body_force, t)
    # (80): A is (N-1)x(N-1), A_ii = -(1/m_i + 1/m_{i+1}), A_{i,i+1} = A_{i+1,i} = 1/m_{i+1}
    A = np.diag(-(1 / m[:-1] + 1 / m[1:])) + np.diag(1 / m[1:-1], 1) + np.diag(1 / m[1:-1], -1)
    Ap = np.zeros((n, n))
    Ap[: n - 1, : n - 1] = np.linalg.inv(A)  # (81)

    def H(p):  # (85): (N x N), H_ii = p_i, H_{i,i+1} = p_{i+1} for i < N, last row zero, times h/2
        out = np.zeros((n, n))
        idx = np.arange(n - 1)
        out[idx, idx] = p[:-1]
        out[idx, idx + 1] = p[1:]
        return 0.5 * h * out

    def G(p):  # (87): (N x N), G_ii = p_i, G_{i,i-1} = p_i, times h/2
        out = np.diag(p.astype(float))
        idx = np.arange(1, n)
        out[idx, idx - 1] = p[1:]
        return 0.5 * h * out

    # (84): W~_i = (h/m_i) W_i - (h/m_{i+1}) W_{i+1}, last entry 0
    Wx = np.zeros(n)
    Wy = np.zeros(n)
    Wx[:-1] = h * wx[:-1] / m[:-1] - h * wx[1:] / m[1:]
    Wy[:-1] = h * wy[:-1] / m[:-1] - h * wy[1:] / m[1:]
    el, dm = joint_moments(body, phi, phid, kappa)
    if muscle_arm is not None:
        w = muscle_arm * body.b_joints
        nu = body.EI / (2 * w**2)
        f_diff = 2 * nu * w * kappa  # f_R - f_L
        f_sum = np.abs(f_diff)  # (58): active regions do not overlap
        # (41): M = (f_L - f_R) w + [2 nu w^2 - (f_L + f_R) h^2 / 4] dphi / h + damping
        el = -f_diff * w + (2 * nu * w**2 - f_sum * h**2 / 4) * np.diff(phi) / h
    Mtilde = moment_torques(el + dm)  # (87): (M_1, M_2 - M_1, ..., -M_{N-1})
    Gc, Gs, Hc, Hs = G(c), G(s), H(c), H(s)
    J = np.diag(body.inertia)
    lhs = J - Gc @ Ap @ Hc - Gs @ Ap @ Hs  # (86)
    rhs = (-Gc @ Ap @ Hs + Gs @ Ap @ Hc) @ (phid**2) + Mtilde + Gc @ Ap @ Wy - Gs @ Ap @ Wx
    phidd = np.linalg.solve(lhs, rhs)
    # (71)-(72) differentiated twice, then (88)-(89)
    Cdd = np.zeros(n)
    Sdd = np.zeros(n)
    cdd = -s * phidd - c * phid**2  # d^2/dt^2 cos(phi)
    sdd = c * phidd - s * phid**2
    Cdd[1:] = np.cumsum(0.5 * h * (cdd[:-1] + cdd[1:]))
    Sdd[1:] = np.cumsum(0.5 * h * (sdd[:-1] + sdd[1:]))
    total = m.sum()
    x1dd = np.sum(h * wx - m * Cdd) / total
    y1dd = np.sum(h * wy - m * Sdd) / total
    return x1dd, y1dd, phidd


# ---------------------------------------------------------------------------------------------
# diagnostics (34)-(35), (55)
# ---------------------------------------------------------------------------------------------
def energy(body, phi, phid, vx, vy, kappa):
    """H: kinetic + elastic energy (J), see the module docstring."""
    h = body.h
    kinetic = 0.5 * np.sum(body.inertia * phid**2 + body.mass * (vx**2 + vy**2), axis=-1)
    strain = np.diff(phi, axis=-1) / h - kappa
    elastic = 0.5 * np.sum(h * body.EI * strain**2, axis=-1)
    return kinetic + elastic


def energy_rate(body, phi, phid, vx, vy, kappa, kappa_t, wx, wy):
    """R = dH/dt from the forces: drag power - damping loss - activation work (W)."""
    h = body.h
    power = h * np.sum(vx * wx + vy * wy, axis=-1)
    dphid = np.diff(phid, axis=-1)
    loss = np.sum(body.delta * dphid**2 / h, axis=-1)
    strain = np.diff(phi, axis=-1) / h - kappa
    activation = np.sum(h * body.EI * strain * kappa_t, axis=-1)
    return power - loss - activation


def angular_momentum(body, x, y, phid, vx, vy):
    """L = sum J phid + m (x yd - xd y), eq. (34) (about the origin), kg m^2/s."""
    return np.sum(body.inertia * phid + body.mass * (x * vy - vx * y), axis=-1)


def linear_momentum(body, vx, vy):
    """(Mx, My) = sum m (xd, yd), eq. (34), kg m/s."""
    return np.sum(body.mass * vx, axis=-1), np.sum(body.mass * vy, axis=-1)


# ---------------------------------------------------------------------------------------------
# periodic ends (App. B.2)
# ---------------------------------------------------------------------------------------------
def accelerations_periodic(body, phi, phid, vx1, vy1, kappa, body_force=None, t=0.0):
    """(x1dd, y1dd, phidd) of a uniform rod with periodic ends (App. B.2).

    Link N is joined to link 1 of the next period: phi_{N+1} = phi_1, f_0 = f_N, g_0 = g_N,
    M_0 = M_N (joint N at s = l), and the period vector sum h (cos phi_i, sin phi_i) has zero
    second derivative, eq. (94). Instead of solving for (f^, g^) through (91)-(95), the closing
    constraint between link N and link 1 is one more row of the augmented system, which is then
    cyclic rather than banded and is solved densely (this mode is a verification tool for
    uniform rods). ``kappa`` has N entries, at the joints s = h, 2h, ..., l.
    """
    n = body.n_links
    h = body.h
    if not body.uniform:
        raise ValueError("periodic ends need a uniform rod (taper = 0 and constant properties)")
    m, J = body.mass[0], body.inertia[0]
    EI = body.EI[0] if body.EI.size else body.youngs_modulus * np.pi * body.a_nodes[0] * body.b_nodes[0] ** 3 / 4
    delta = body.delta[0] if body.delta.size else 0.0
    c, s = np.cos(phi), np.sin(phi)
    _, _, wx, wy = body_forces(body, phi, phid, vx1, vy1, body_force, t)
    nxt = np.roll(np.arange(n), -1)
    prv = np.roll(np.arange(n), 1)
    moments = EI * ((phi[nxt] - phi) / h - kappa) + delta * (phid[nxt] - phid) / h  # joints 1..N
    torques = moments - moments[prv]
    # unknowns: ax (0..n-1), ay (n..2n-1), aphi (2n..3n-1), f (3n..4n-1), g (4n..5n-1)
    A = np.zeros((5 * n, 5 * n))
    b = np.zeros(5 * n)
    i = np.arange(n)
    ax, ay, ap, jf, jg = i, n + i, 2 * n + i, 3 * n + i, 4 * n + i
    A[ax, ax] = m
    A[ax, jf] -= 1.0
    A[ax, jf[prv]] += 1.0
    A[ay, ay] = m
    A[ay, jg] -= 1.0
    A[ay, jg[prv]] += 1.0
    A[ap, ap] = J
    A[ap, jf] += 0.5 * h * s
    A[ap, jf[prv]] += 0.5 * h * s
    A[ap, jg] -= 0.5 * h * c
    A[ap, jg[prv]] -= 0.5 * h * c
    # constraint rows for joints i = 1..N (joint N closes the period)
    A[jf, ax] -= 1.0
    A[jf, ax[nxt]] += 1.0
    A[jf, ap] += 0.5 * h * s
    A[jf, ap[nxt]] += 0.5 * h * s[nxt]
    A[jg, ay] -= 1.0
    A[jg, ay[nxt]] += 1.0
    A[jg, ap] -= 0.5 * h * c
    A[jg, ap[nxt]] -= 0.5 * h * c[nxt]
    w2 = phid**2
    b[ax], b[ay], b[ap] = h * wx, h * wy, torques
    b[jf] = -0.5 * h * (c * w2 + c[nxt] * w2[nxt])
    b[jg] = -0.5 * h * (s * w2 + s[nxt] * w2[nxt])
    sol = np.linalg.solve(A, b)
    return sol[0], sol[n], sol[2 * n: 3 * n]
