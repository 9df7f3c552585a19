"""Reactive (added-mass) fluid forces on a given midline: Lighthill's elongated-body theory.

Beyond the paper, which leaves added mass out (Sect. 2.1) and names better hydrodynamics its most
critical open problem (Sect. 5). :func:`lighthill_forces` evaluates the reactive forces for a
*given* midline motion -- digitised kinematics, a prescribed shape, or a run of the simulator --
so that they can be compared with the resistive (Taylor) forces. :class:`LinkModel` is the same
theory on the rod's rigid links, for the dynamics (``simulate(hydrodynamics=...)``): its added
mass enters the banded solve, its velocity-dependent forces the right-hand side.

Theory (planar, Lighthill 1960, J. Fluid Mech. 9, 305-317; Lighthill 1971, Proc. R. Soc. B 179,
125-138; in this local form e.g. Candelier, Boyer & Leroyer 2011, J. Fluid Mech. 674, 196-226).
Each cross-section carries the added mass per unit length

    m_a(s) = C_a rho_f pi a(s)^2

(a the half-height normal to the swimming plane, as the paper's drag radius; C_a = 1 for a thin
section), and the fluid momentum per unit length m_a w n, where n is the unit normal of the
midline, tau its unit tangent, and w = v . n, u = v . tau the normal and tangential velocities of
the section (v = dr/dt at fixed material point s, the fluid at rest far away). The reactive
force per unit length on the body is

    f(s, t) = -d/dt (m_a w n) + d/ds (m_a u w n - 1/2 m_a w^2 tau),

and the total force is Lighthill's (1971)

    F(t) = -d/dt integral_0^l m_a w n ds + Q(l),   Q = m_a u w n - 1/2 m_a w^2 tau,

the rate of change of the fluid momentum alongside the body and the momentum shed into the wake
at the tail -- for any m_a(0): the momentum balance is over the fluid beside the body, and the
head sheds nothing (Lighthill 1971). The force density integrates to F - Q(0), so the body also
feels a point force Q(0) at the head (zero for a pointed nose, m_a(0) = 0; not zero for the
paper's uniform rod). Taking the total as Q(l) - Q(0) instead -- the head as a second trailing
edge -- is an error, not a convention: on the uniform rod it cancels the thrust (tested). Its
mean, for a small-amplitude wave h(x, t) on a body moving at U, is Lighthill's (1960) thrust
1/2 m_a(l) <h_t^2 - U^2 h_x^2> at the tail, with efficiency (1 + U/V)/2 for a wave of speed V.
The body's rate of work on the fluid is -integral f . v ds - Q(0) . v(0) (``power_to_fluid``,
the head's point force included; = dT/dt - 1/2 m_a u w^2 at the tail): in steady swimming the
kinetic energy left in the wake per unit time, so that Lighthill's efficiency is
T U / (T U + power_to_fluid) with T the mean thrust.

Assumptions: slender body (sections change slowly along s), inviscid potential flow around each
section, no vortex shedding except through the tail term, planar motion. All inputs and outputs
SI: m, s, kg/m, N, N m, W.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from anguilla.common import validation

#: default added-mass coefficient C_a of a section (1: a thin plate or a circle, per unit length)
ADDED_MASS_COEFFICIENT = 1.0


def added_mass(radius, fluid_density=1.0e3, coefficient=ADDED_MASS_COEFFICIENT):
    """m_a = C_a rho_f pi a^2 per unit length (kg/m) for half-heights ``radius`` a (m)."""
    a = validation.real_array("radius", radius, 0.0)
    rho = validation.real("fluid_density", fluid_density, 0.0, low_open=True)
    ca = validation.real("coefficient", coefficient, 0.0)
    return ca * rho * np.pi * a**2


@dataclass(frozen=True)
class ReactiveForces:
    """Lighthill's reactive forces on a sampled midline (SI)."""

    t: np.ndarray  #: sample times, s
    force: np.ndarray  #: total force on the body, (n_times, 2), N: Lighthill's -dP/dt + Q(l)
    force_distributed: np.ndarray  #: the same from integrating f(s, t) along s plus Q(0), N (a check)
    per_length: np.ndarray  #: f(s, t), (n_times, n_points, 2), N/m
    power_to_fluid: np.ndarray  #: -integral f . v ds - Q(0) . v(0), W: the body's rate of work on the fluid
    head_force: np.ndarray  #: Q(0), (n_times, 2), N: the point force at the head (0 for a pointed nose)
    fluid_momentum: np.ndarray  #: integral m_a w n ds, (n_times, 2), kg m/s

    def mean_force(self):
        """Mean total force over the samples (use whole periods), N."""
        return self.force.mean(axis=0)


def _check_head_first(x, y):
    """Refuse a midline given tail first: its body wave travels from the last point to the first.

    Lighthill's forces take column 0 as the head; reversed, the tail's momentum flux is taken at the
    head and the thrust changes sign (it gave +3.4e-5 N for -3.8e-3 N). The lateral motion about each
    frame's centre, across the mean body axis, has an analytic signal in time whose phase falls along
    the points for a head-to-tail wave; a motion without a travelling wave (a rigid rod pushed
    sideways, a standing wave) is not judged.
    """
    from scipy import signal

    if x.shape[0] < 8:
        return
    axis = np.array([np.mean(x[:, -1] - x[:, 0]), np.mean(y[:, -1] - y[:, 0])])
    if not np.hypot(*axis) > 0:
        return
    normal = np.array([-axis[1], axis[0]]) / np.hypot(*axis)
    lateral = (x - x.mean(axis=1, keepdims=True)) * normal[0] + (y - y.mean(axis=1, keepdims=True)) * normal[1]
    z = signal.hilbert(lateral - lateral.mean(axis=0), axis=0)
    pair = np.mean(z[:, 1:] * np.conj(z[:, :-1]), axis=0)
    if not np.sum(np.abs(pair)) > 0:
        return
    waves = float(np.sum(np.abs(pair) * -np.angle(pair)) / np.sum(np.abs(pair)) * len(pair) / (2 * np.pi))
    if waves < -0.1:
        raise ValueError(f"the body wave travels from the last point to the first ({-waves:.2g} waves along the "
                         "body): give the points head first (column 0 the head), e.g. x[:, ::-1], y[:, ::-1]")


def lighthill_forces(t, x, y, mass_per_length):
    """Reactive forces of Lighthill's theory on the midline (x, y)(t, s) (see the module docstring).

    Parameters
    ----------
    t : array (n_times,)
        Uniformly spaced times, s.
    x, y : arrays (n_times, n_points)
        Positions of the same material points, head (column 0) to tail, equally spaced in arc
        length, m.
    mass_per_length : float or array (n_points,)
        m_a at the points, kg/m (e.g. :func:`added_mass`); m_a(0) need not vanish (the head's
        point force Q(0) is then part of the force density's total and of the power).

    Returns
    -------
    ReactiveForces
        Time derivatives and s-derivatives are second-order finite differences
        (``numpy.gradient``, one-sided second order at the ends), integrals along s the
        trapezoidal rule; average over whole periods.
    """
    t = validation.real_array("t", t)
    if t.ndim != 1:
        raise ValueError(f"t must be one-dimensional (the sample times), got shape {t.shape}")
    x = validation.real_array("x", x)
    y = validation.real_array("y", y)
    if x.ndim != 2 or x.shape != y.shape or x.shape[0] != t.size or x.shape[1] < 3 or t.size < 3:
        raise ValueError(f"x and y must be (n_times >= 3, n_points >= 3) with one row per time; got "
                         f"{x.shape}, {y.shape} and {t.size} times")
    dt = np.diff(t)
    # uniform to 1e-6, or to the rounding of the times themselves (Unix timestamps of a video were
    # refused), as anguilla.analysis.kinematics.analyse allows
    if np.any(dt <= 0) or np.ptp(dt) > max(1e-6 * dt.mean(), 8 * np.finfo(float).eps * np.max(np.abs(t))):
        raise ValueError(f"t must be strictly increasing and uniformly spaced (steps from {dt.min():.6g} to "
                         f"{dt.max():.6g} s)")
    _check_head_first(x, y)
    m = validation.real_array("mass_per_length", mass_per_length, 0.0)
    if m.ndim > 1 or (m.ndim == 1 and m.shape != x.shape[1:]):
        raise ValueError(f"mass_per_length must be one number or one per point ({x.shape[1]}), got shape "
                         f"{m.shape}")
    m = np.broadcast_to(m, x.shape[1:])
    step = float(dt.mean())
    # arc length of the points (time mean; the midline is inextensible in the simulator)
    seg = np.hypot(np.diff(x, axis=1), np.diff(y, axis=1))
    if not np.all(seg > 0):
        i, j = np.argwhere(~(seg > 0))[0]
        raise ValueError(f"points {j} and {j + 1} coincide at t = {t[i]:.6g} s: the midline needs distinct "
                         "points (its tangent is undefined there)")
    s = np.concatenate([[0.0], np.cumsum(seg.mean(axis=0))])
    # tangent and normal from the s-derivative (second order), velocity from the t-derivative
    xs, ys = np.gradient(x, s, axis=1, edge_order=2), np.gradient(y, s, axis=1, edge_order=2)
    norm = np.hypot(xs, ys)
    tau = np.stack([xs / norm, ys / norm], -1)
    n = np.stack([-tau[..., 1], tau[..., 0]], -1)
    v = np.stack([np.gradient(x, step, axis=0, edge_order=2), np.gradient(y, step, axis=0, edge_order=2)], -1)
    w = np.sum(v * n, axis=-1)
    u = np.sum(v * tau, axis=-1)
    momentum = (m * w)[..., None] * n                                  # m_a w n per length
    flux = (m * u * w)[..., None] * n - 0.5 * (m * w * w)[..., None] * tau
    per_length = -np.gradient(momentum, step, axis=0, edge_order=2) + np.gradient(flux, s, axis=1, edge_order=2)
    total_momentum = np.trapezoid(momentum, s, axis=1)
    # Lighthill (1971): the tail's momentum flux and the change of the fluid momentum; the head's
    # flux is not a term of the total (it is the point force the density leaves out)
    force = -np.gradient(total_momentum, step, axis=0, edge_order=2) + flux[:, -1]
    head_force = flux[:, 0]
    power = (-np.trapezoid(np.sum(per_length * v, axis=-1), s, axis=1)
             - np.sum(head_force * v[:, 0], axis=-1))
    return ReactiveForces(t=t, force=force, force_distributed=np.trapezoid(per_length, s, axis=1) + head_force,
                          per_length=per_length, power_to_fluid=power, head_force=head_force,
                          fluid_momentum=total_momentum)


@dataclass(frozen=True)
class LinkModel:
    """Lighthill's reactive forces on the rigid links of the discretised rod (strip theory).

    Each link i (midpoint velocity v_i, angle phi_i, rate omega_i, tangent tau_i, normal n_i,
    length h) carries the fluid momentum of its sections, m_a (w_i + omega_i xi) n_i at distance
    xi from its midpoint, w_i = v_i . n_i; so its added mass is m_a h along n_i only (none along
    tau_i) and its added rotary inertia m_a h^3 / 12. Integrating the force density of the module
    docstring over the link:

    - -d/dt of the fluid momentum: -m_a h (a_i . n_i) n_i - (m_a h^3 / 12) omega_i' (the added
      inertia, which :func:`anguilla.rod.mechanics.solve_augmented` puts into the matrix) plus the
      velocity terms m_a h omega_i (u_i n_i + w_i tau_i) (:meth:`forces`);
    - d/ds of the momentum flux Q = m_a (u w n - 1/2 w^2 tau): Q_{i+1} - Q_i between the link's
      ends, with torque (h / 2) (Q_i + Q_{i+1}) . n_i - m_a h u_i w_i about the midpoint. Q_j is
      taken at the joints -- with the joint's velocity, its tangent the mean of the two links'
      and m_a their mean -- and at the head and the tail with the end link's angle and m_a
      extrapolated half a link (second order in h; any choice keeps the identities below).

    With Q shared by neighbouring links the sum over links telescopes: the total force is
    exactly the discrete form of Lighthill's (1971) -d/dt of the fluid momentum plus the tail's
    flux Q_N. And the power of these forces on the rod is exactly -dT/dt + 1/2 m_a u w^2 at the
    tail, with T = sum 1/2 m_a h (w_i^2 + omega_i^2 h^2 / 12) the fluid's kinetic energy
    (:meth:`kinetic_energy`) and the tail term the energy carried into the wake
    (:meth:`wake_power`): the energy balance of a run closes with them to the integrator's
    accuracy.

    The head. Lighthill's total force has no head term for any m_a(0): only the tail sheds
    momentum (Lighthill 1971). So Q_0 = 0 at the head: the head link's force is Q_1 - 0, the
    strip density's Q_1 - Q(0) plus the head's point force Q(0) (see the module docstring) --
    the right formula for the paper's blunt uniform rod as for a pointed nose. (Taking Q_0 with
    the head section's m_a, as an earlier version offered for "a blunt head", counts the head as
    a second trailing edge: an error, shown in tests/test_reactive.py.)

    ``mass_per_length`` is m_a at the link midpoints (kg/m, :func:`added_mass` of the drag radii);
    ``h`` the link length (m).
    """

    mass_per_length: np.ndarray
    h: float

    def __post_init__(self):
        # checked once, at construction (a negative h gave negative added masses)
        object.__setattr__(self, "mass_per_length", validation.real_array("mass_per_length", self.mass_per_length, 0.0))
        if self.mass_per_length.ndim != 1 or self.mass_per_length.size < 1:
            raise ValueError(f"mass_per_length must be one number per link, got shape {self.mass_per_length.shape}")
        object.__setattr__(self, "h", validation.real("h", self.h, 0.0, low_open=True))

    @classmethod
    def for_body(cls, body, fluid_density=1.0e3, coefficient=ADDED_MASS_COEFFICIENT):
        """The link model of ``body``: m_a from its added-mass half-depths at the link midpoints
        (``body.depth_nodes``: the drag radii a, unless the body has median fins)."""
        return cls(added_mass(body.depth_nodes, fluid_density, coefficient), float(body.h))

    @property
    def normal_mass(self):
        """Added mass m_a h of each link along its normal, kg."""
        return self.mass_per_length * self.h

    @property
    def rotary_inertia(self):
        """Added rotary inertia m_a h^3 / 12 of each link about its midpoint, kg m^2."""
        return self.mass_per_length * self.h**3 / 12.0

    def _joints(self, phi, phid, vx, vy):
        """Tangents, velocities and m_a at the N + 1 joints (head end, interior joints, tail end)."""
        h, m = self.h, self.mass_per_length
        c, s = np.cos(phi), np.sin(phi)
        # velocity of the tail-ward end of each link, v_i + (h/2) omega_i n_i (= the head-ward end of
        # link i + 1), and of the head
        ex, ey = vx + 0.5 * h * phid * -s, vy + 0.5 * h * phid * c
        jvx = np.concatenate([[vx[0] - 0.5 * h * phid[0] * -s[0]], ex])
        jvy = np.concatenate([[vy[0] - 0.5 * h * phid[0] * c[0]], ey])
        # interior joints: the mean of the two links' tangents; the ends: the end link's angle
        # extrapolated by half its turn to the next link, and m_a extrapolated linearly, so that
        # the end terms are those of the continuum at second order in h (with the end link's own
        # tangent they differ by O(h kappa))
        tx = c[:-1] + c[1:]
        ty = s[:-1] + s[1:]
        norm = np.hypot(tx, ty)
        if len(phi) > 1:
            head, tail = 1.5 * phi[0] - 0.5 * phi[1], 1.5 * phi[-1] - 0.5 * phi[-2]
            m_tail = max(1.5 * m[-1] - 0.5 * m[-2], 0.0)
        else:
            head = tail = phi[0]
            m_tail = m[0]
        m_head = 0.0  # no momentum flux at the head (Lighthill 1971; see the class docstring)
        tx = np.concatenate([[np.cos(head)], tx / norm, [np.cos(tail)]])
        ty = np.concatenate([[np.sin(head)], ty / norm, [np.sin(tail)]])
        mj = np.concatenate([[m_head], 0.5 * (m[:-1] + m[1:]), [m_tail]])
        return tx, ty, jvx, jvy, mj

    def _fluxes(self, phi, phid, vx, vy):
        tx, ty, jvx, jvy, mj = self._joints(phi, phid, vx, vy)
        u = jvx * tx + jvy * ty
        w = -jvx * ty + jvy * tx
        qx = mj * (u * w * -ty - 0.5 * w * w * tx)
        qy = mj * (u * w * tx - 0.5 * w * w * ty)
        return qx, qy, u, w, mj

    def forces(self, phi, phid, vx, vy):
        """The velocity-dependent reactive force (N) and torque (N m) on each link.

        Everything but the added-inertia terms, which multiply the accelerations. ``phi``,
        ``phid``: link angles and rates; ``vx``, ``vy``: midpoint velocities (m/s), all (N,).
        """
        h, m = self.h, self.mass_per_length
        c, s = np.cos(phi), np.sin(phi)
        u = vx * c + vy * s
        w = -vx * s + vy * c
        qx, qy, _, _, _ = self._fluxes(phi, phid, vx, vy)
        fx = m * h * phid * (u * -s + w * c) + qx[1:] - qx[:-1]
        fy = m * h * phid * (u * c + w * s) + qy[1:] - qy[:-1]
        torque = (0.5 * h * ((qx[1:] + qx[:-1]) * -s + (qy[1:] + qy[:-1]) * c) - m * h * u * w)
        return fx, fy, torque

    def momentum(self, phi, vx, vy):
        """The fluid momentum sum m_a h w_i n_i, (Px, Py) in kg m/s (works on time series too)."""
        s, c = np.sin(phi), np.cos(phi)
        w = -vx * s + vy * c
        return np.sum(self.normal_mass * w * -s, axis=-1), np.sum(self.normal_mass * w * c, axis=-1)

    def end_flux(self, phi, phid, vx, vy):
        """Q at the tail (Q_0 = 0 at the head), (N, N): with -d/dt of :meth:`momentum`, the total
        reactive force on the rod (Lighthill 1971; the link forces sum to it exactly)."""
        qx, qy, _, _, _ = self._fluxes(phi, phid, vx, vy)
        return qx[-1] - qx[0], qy[-1] - qy[0]

    def total_force(self, t, phi, phid, vx, vy):
        """The total reactive force on the rod over sampled states, (len(t), 2) in N.

        -d/dt of :meth:`momentum` (``numpy.gradient`` in t, second order) plus :meth:`end_flux`:
        what the link forces and added-inertia forces of the run sum to. ``t`` (s) uniformly
        spaced; ``phi``, ``phid``, ``vx``, ``vy`` of shape (len(t), N).
        """
        px, py = self.momentum(phi, vx, vy)
        ends = np.array([self.end_flux(phi[i], phid[i], vx[i], vy[i]) for i in range(len(t))])
        return np.stack([-np.gradient(px, t), -np.gradient(py, t)], -1) + ends

    def kinetic_energy(self, phi, phid, vx, vy):
        """T = sum 1/2 m_a h (w_i^2 + omega_i^2 h^2 / 12), J (works on time series too)."""
        w = -vx * np.sin(phi) + vy * np.cos(phi)
        return 0.5 * np.sum(self.normal_mass * w**2 + self.rotary_inertia * phid**2, axis=-1)

    def wake_power(self, phi, phid, vx, vy):
        """1/2 m_a u w^2 at the tail (none at the head), W: the reactive forces' power on the rod
        that is not -dT/dt (negative when energy goes into the wake). One state, (N,) arrays."""
        _, _, u, w, mj = self._fluxes(phi, phid, vx, vy)
        return 0.5 * (mj[-1] * u[-1] * w[-1] ** 2 - mj[0] * u[0] * w[0] ** 2)
