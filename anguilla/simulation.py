"""``anguilla.simulate``: the actuated elastic rod in a fluid (Sects. 3-4, App. B).

Defaults are the paper's base case (Sect. 4.3): a uniform circular rod, l = 20 cm, a = b = 1 cm,
rho = 1 g/cm^3, E = 0.7 MPa, delta as read in NOTES.md, N = 40, in water with Taylor's drag
(C_N = 1), actuated by the curvature of the intrinsic sine of amplitude B = 2.5 cm travelling
head -> tail at u = 40 cm/s (2 Hz), starting at rest in the discrete intrinsic shape. All
arguments and results are SI.

Time integration (see :mod:`anguilla._kernels`): SBDF2 with the internal moments implicit, at a
fixed step ``dt`` (default 0.5 ms; results sampled every 1 ms, the paper's tau). ``method`` may instead name a scipy
``solve_ivp`` method ("RK45", "DOP853", "Radau", ...) with ``rtol``/``atol``: that is the slow
reference path used by the verification tests.

Mean asymptotic speed (MAS, NOTES.md): with T = 1/f the activation period and u the wave
speed, the one-period speed is Vbar(t) = |X(t) - X(t - T)| / (T u), X the mass centre; MAS is
Vbar at the end of the run (an average over the last period). ``time_to_mas`` is the first
time after which Vbar stays within 0.01 of the MAS. With ``until_converged=True`` the run goes
on period by period (up to ``t_end``) until Vbar at the ends of three successive periods agree
within ``mas_tolerance``.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from scipy import integrate

from anguilla import activation as act
from anguilla import body as bodymod
from anguilla import muscle, rod, taylor, validation

__all__ = ["simulate", "SimulationResult", "SimulationError", "taylor_drag_law"]

SCIPY_METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")


class SimulationError(RuntimeError):
    """A run failed (non-finite state, solver failure); ``.result`` holds what was computed."""

    def __init__(self, message, result=None):
        super().__init__(message)
        self.result = result


def taylor_drag_law(body, fluid_density=1.0e3, viscosity=1.0e-3, normal_coefficient=1.0):
    """Taylor's drag (9)-(11) at the link midpoints as a body-force law (x, y, vx, vy, phi, t).

    The interface for user force laws: a callable ``law(x, y, vx, vy, phi, t)`` receiving the
    midpoints (m), their velocities (m/s) and the link angles, returning (Wx, Wy), the force per
    unit length on each link (N/m).
    """
    radius = body.a_nodes

    def law(x, y, vx, vy, phi, t):
        c, s = np.cos(phi), np.sin(phi)
        f_n, f_t = taylor.drag_components(-s * vx + c * vy, c * vx + s * vy, radius,
                                          fluid_density=fluid_density, viscosity=viscosity,
                                          normal_coefficient=normal_coefficient)
        return f_n * s - f_t * c, -f_n * c - f_t * s

    law.taylor = (fluid_density, viscosity, normal_coefficient)
    return law


@dataclass
class SimulationResult:
    """The sampled trajectory of a run and its diagnostics (all SI).

    The state is stored in the reduced coordinates of Appendix B: the midpoint (x1, y1) of the
    head link and the link angles phi (shape (len(t), N)), with their rates.
    """

    t: np.ndarray  #: sample times, s (evenly spaced)
    x1: np.ndarray
    y1: np.ndarray
    phi: np.ndarray  #: link angles, rad, (len(t), N)
    vx1: np.ndarray
    vy1: np.ndarray
    phid: np.ndarray  #: angular rates, rad/s
    body: bodymod.Body
    curvature: object  #: the activation kappa(s, t)
    body_force: object  #: the force law, or None
    period: float  #: activation period T, s
    wave_speed: float  #: u, m/s
    parameters: dict = field(default_factory=dict)
    complete: bool = True  #: False if the run stopped early (see SimulationError)

    # --- kinematics ----------------------------------------------------------------------
    def midpoints(self):
        """Midpoints of all links, x and y of shape (len(t), N), m."""
        return rod.positions(self.body.h, self.x1, self.y1, self.phi)

    def midpoint_velocities(self):
        return rod.velocities(self.body.h, self.vx1, self.vy1, self.phi, self.phid)

    @cached_property
    def com(self):
        """Mass-centre positions, shape (len(t), 2), m."""
        x, y = self.midpoints()
        m = self.body.mass
        return np.stack([x @ m, y @ m], axis=-1) / m.sum()

    @cached_property
    def com_velocity(self):
        """Mass-centre velocities, shape (len(t), 2), m/s."""
        vx, vy = self.midpoint_velocities()
        m = self.body.mass
        return np.stack([vx @ m, vy @ m], axis=-1) / m.sum()

    @cached_property
    def head(self):
        """The head end s = 0 (front of link 1), shape (len(t), 2), m."""
        h = self.body.h
        p0 = self.phi[:, 0]
        return np.stack([self.x1 - 0.5 * h * np.cos(p0), self.y1 - 0.5 * h * np.sin(p0)], -1)

    def shapes(self, times, frame="lab"):
        """Centrelines at the sample times nearest to ``times``: array (len(times), N + 1, 2), m.

        The N + 1 points are the head, the joints and the tail. ``frame="com"`` subtracts the
        mass centre at that time; ``frame="aligned"`` also turns every shape by one fixed angle,
        minus the body's mean orientation over the last activation period (the mass-weighted mean
        link angle), so that the body lies along +x with its head at the left and its yawing in
        the period is kept (as in the paper's Fig. 10).
        """
        validation.choice("frame", frame, ("lab", "com", "aligned"))
        times = np.atleast_1d(validation.real_array("times", times, self.t[0], self.t[-1]))
        idx = np.clip(np.rint((times - self.t[0]) / (self.t[1] - self.t[0])).astype(int), 0,
                      len(self.t) - 1)
        h = self.body.h
        heads, coms = self.head, self.com
        out = np.empty((len(idx), self.body.n_links + 1, 2))
        for j, i in enumerate(idx):
            ph = self.phi[i]
            head = heads[i]
            pts = head + np.concatenate([[[0.0, 0.0]], np.cumsum(
                h * np.stack([np.cos(ph), np.sin(ph)], -1), axis=0)])
            if frame != "lab":
                pts = pts - coms[i]
            out[j] = pts
        if frame == "aligned":
            k = min(self.samples_per_period, len(self.t) - 1)
            theta = float(np.mean(self.phi[-k - 1:] @ self.body.mass) / self.body.total_mass)
            c, s_ = np.cos(-theta), np.sin(-theta)
            out = out @ np.array([[c, s_], [-s_, c]])
        return out

    # --- swimming speed -------------------------------------------------------------------
    @property
    def samples_per_period(self):
        return int(round(self.period / (self.t[1] - self.t[0])))

    def period_speed(self):
        """Vbar(t) = |X(t) - X(t - T)| / (T u) for t >= T (NaN before), dimensionless."""
        k = self.samples_per_period
        X = self.com
        out = np.full(len(self.t), np.nan)
        if len(self.t) > k:
            out[k:] = np.linalg.norm(X[k:] - X[:-k], axis=1) / (self.period * self.wave_speed)
        return out

    def period_speed_x(self):
        """Like :meth:`period_speed` but for the displacement along -x only."""
        k = self.samples_per_period
        X = self.com
        out = np.full(len(self.t), np.nan)
        if len(self.t) > k:
            out[k:] = -(X[k:, 0] - X[:-k, 0]) / (self.period * self.wave_speed)
        return out

    @property
    def mas(self):
        """Mean asymptotic speed V/u: Vbar over the last period (NaN if shorter than one)."""
        return float(self.period_speed()[-1])

    @property
    def time_to_mas(self):
        """First time (s) after which Vbar stays within 0.01 of the MAS (NaN if never)."""
        return self.time_to_reach(0.01)

    def time_to_reach(self, band=0.01, speed="path"):
        """First time (s) after which the one-period speed stays within ``band`` of its final value.

        ``speed="path"``: Vbar (displacement magnitude, the default definition); ``"x"``: the
        component along -x only (the paper's "rod swimming in the -x direction" may mean it).
        """
        band = validation.real("band", band, 0.0, 1.0, low_open=True)
        vbar = self.period_speed() if speed == "path" else self.period_speed_x()
        mas = vbar[-1]
        if not np.isfinite(mas):
            return float("nan")
        outside = np.flatnonzero(~(np.abs(vbar - mas) <= band))
        if outside.size == 0:
            return float(self.t[0])
        last = outside[-1]
        return float(self.t[last + 1]) if last + 1 < len(self.t) else float("nan")

    def turning_rate(self):
        """Rate of turning (rad/s, positive counter-clockwise, i.e. to the swimmer's left).

        The angle between the mass centre's displacements over the last two activation
        periods, divided by the period (NaN if the run is shorter than two periods).
        """
        k = self.samples_per_period
        if len(self.t) <= 2 * k:
            return float("nan")
        X = self.com
        d1, d0 = X[-1] - X[-1 - k], X[-1 - k] - X[-1 - 2 * k]
        return float(np.angle(complex(*d1) / complex(*d0)) / self.period)

    @property
    def heading(self):
        """Direction of the mass centre's displacement over the last period, rad (pi: along -x)."""
        k = self.samples_per_period
        X = self.com
        d = X[-1] - X[-1 - k]
        return float(np.arctan2(d[1], d[0]))

    # --- energy and momenta (34) ----------------------------------------------------------
    def _kappa(self):
        ev = self.curvature.prepare(self.body.s_joints)
        pairs = [ev(t) for t in self.t]
        return np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])

    def energy(self):
        """H(t), J (kinetic + elastic; see anguilla.rod)."""
        vx, vy = self.midpoint_velocities()
        kappa, _ = self._kappa()
        return rod.energy(self.body, self.phi, self.phid, vx, vy, kappa)

    def energy_rate(self):
        """R(t) = dH/dt from the forces (W), eq. (35)/(55) in the form of anguilla.rod."""
        x, y = self.midpoints()
        vx, vy = self.midpoint_velocities()
        kappa, kappa_t = self._kappa()
        if self.body_force is None:
            wx = wy = np.zeros_like(vx)
        else:
            w = [self.body_force(x[i], y[i], vx[i], vy[i], self.phi[i], self.t[i])
                 for i in range(len(self.t))]
            wx = np.array([a for a, _ in w])
            wy = np.array([b for _, b in w])
        return rod.energy_rate(self.body, self.phi, self.phid, vx, vy, kappa, kappa_t, wx, wy)

    def angular_momentum(self):
        """L(t) about the origin, kg m^2/s, eq. (34)."""
        x, y = self.midpoints()
        vx, vy = self.midpoint_velocities()
        return rod.angular_momentum(self.body, x, y, self.phid, vx, vy)

    def linear_momentum(self):
        """(Mx, My)(t), kg m/s, shape (len(t), 2), eq. (34)."""
        vx, vy = self.midpoint_velocities()
        return np.stack(rod.linear_momentum(self.body, vx, vy), axis=-1)

    def energy_errors(self, rule="rectangle"):
        """E^n = |H^{n+1} - H^n - tau R^n| / H^n of eq. (56) (``rule="trapezoid"``: R averaged)."""
        validation.choice("rule", rule, ("rectangle", "trapezoid"))
        H = self.energy()
        R = self.energy_rate()
        tau = self.t[1] - self.t[0]
        work = tau * R[:-1] if rule == "rectangle" else 0.5 * tau * (R[:-1] + R[1:])
        return np.abs(H[1:] - H[:-1] - work) / H[:-1]

    def summary(self):
        """A few lines of text: parameters and results."""
        p = self.parameters
        lines = [
            f"anguilla rod: N = {self.body.n_links}, l = {self.body.length * 100:g} cm, "
            f"E = {self.body.youngs_modulus / 1e6:g} MPa, B = {p.get('amplitude', float('nan')) * 100:g} cm, "
            f"u = {self.wave_speed * 100:g} cm/s, fluid = {p.get('fluid')}",
            f"simulated {self.t[-1] - self.t[0]:g} s ({len(self.t)} samples), method {p.get('method')}"
            + ("" if self.complete else "  [INCOMPLETE]"),
            f"MAS = {self.mas:.5f} (V/u), time to MAS = {self.time_to_mas:.3f} s, "
            f"heading = {np.degrees(self.heading):.2f} deg",
        ]
        return "\n".join(lines)


def _initial_state(body, curvature, initial_state):
    n = body.n_links
    if initial_state is None:
        # at rest in the discrete intrinsic shape, phi_{i+1} - phi_i = h kappa_i(0), mean angle 0
        kappa0 = curvature.prepare(body.s_joints)(0.0)[0]
        phi = np.concatenate([[0.0], np.cumsum(body.h * kappa0)])
        phi -= np.average(phi, weights=body.mass)
        x, y = rod.positions(body.h, 0.0, 0.0, phi)
        m = body.mass
        x1, y1 = -(x @ m) / m.sum(), -(y @ m) / m.sum()  # mass centre at the origin
        return np.concatenate([[x1, y1], phi]), np.zeros(n + 2)
    q = np.asarray(initial_state.get("q"), float)
    v = np.asarray(initial_state.get("v", np.zeros(n + 2)), float)
    if q.shape != (n + 2,) or v.shape != (n + 2,) or not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
        raise ValueError(f"initial_state must hold finite 'q' and 'v' of shape ({n + 2},) "
                         "= (x1, y1, phi_1..phi_N) and their rates")
    return q, v


def simulate(*, amplitude=0.025, length=0.2, radius=0.01, height=None, n_links=40,
             density=1.0e3, youngs_modulus=0.7e6, damping_coefficient=bodymod.DEFAULT_DAMPING_COEFFICIENT,
             damping=None, taper=0.0, circular=True, activation="constant-curvature",
             mean_curvature=0.0, wavelengths=1.0, frequency=2.0, reference_modulus=0.7e6,
             softening=False, fluid=True, fluid_density=1.0e3, viscosity=1.0e-3,
             normal_coefficient=1.0, t_end=10.0, dt=5.0e-4, output_interval=1.0e-3,
             until_converged=False, mas_tolerance=1.0e-4, method="sbdf2", rtol=1e-8, atol=1e-10,
             initial_state=None, prescribed_shape=None, ends="free", muscle_arm=1.0):
    """Simulate the actuated rod (Sects. 3-4, App. B); returns a :class:`SimulationResult`.

    Parameters (SI; defaults: the base case of Sect. 4.3)
    ----------
    amplitude : float
        B, m: amplitude of the intrinsic sine whose curvature is the activation (default 0.025).
    length, radius, height : float
        l, the head width semi-axis b0 and height semi-axis a0 (default a0 = b0), m.
    n_links : int
        N >= 2.
    density, youngs_modulus : float
        rho (kg/m^3), E (Pa).
    damping_coefficient, damping
        delta_bar (N s) in delta = 2 b^2 delta_bar, or delta(s) itself (N m^2 s); see anguilla.body.
    taper : float
        r in b(s) = b0 (1 - r s/l), 0 <= r < 1.
    circular : bool
        a = b along the body (True) or a fixed at a0 (False).
    activation : {"constant-curvature", "constant-activation"} or callable
        The preferred curvature (see :func:`anguilla.activation.sine_activation`), or any
        ``kappa(s, t)`` callable (1/m) -- e.g. an :class:`anguilla.activation.SineCurvature`
        or the muscle model's.
    mean_curvature : float
        kappa_bar, 1/m, added to the sine activation (turning, Fig. 9).
    wavelengths, frequency : float
        Wavelengths of activation per body length (default 1) and frequency f (Hz, default 2).
    reference_modulus : float
        E_ref of the "constant-activation" variant (Pa).
    softening : bool
        Include the co-activation softening terms of (42) (Sect. 4.3.4), in the consistent form
        derived from (42), (43), (47) and (58) with non-overlapping left/right activity:
        EI -> EI (1 - h^2 |kappa| / (4 alpha b)) and kappa -> kappa / (1 - h^2 |kappa| /
        (4 alpha b)) at each joint and time, so that the active moment EI kappa is unchanged
        (in the paper's notation E -> E - h^2 |kappa_sin| / (4 alpha b^2) with kappa_sin = E b
        kappa, the form of (59)). Supported with method="sbdf2" and Taylor's drag or no fluid;
        the energy diagnostics assume it off.
    muscle_arm : float
        alpha in (0, 1]: the muscle moment arm w = alpha b of (43), used by the softening.
    fluid : bool or callable
        True: Taylor's drag (9)-(11) at the link midpoints; False: no body force; a callable
        ``law(x, y, vx, vy, phi, t) -> (Wx, Wy)`` (N/m per link) for another force law.
    fluid_density, viscosity, normal_coefficient
        rho_f (kg/m^3), mu (Pa s), C_N of Taylor's drag.
    t_end : float
        Duration, s (with ``until_converged``: the longest run).
    dt : float
        Time step of the SBDF2 integrator, s (default 5e-4: MAS of the base case within 1e-3
        of its dt -> 0 limit; the error falls as dt^2).
    output_interval : float
        Sampling interval of the result, s; a multiple of ``dt`` (default 1e-3).
    until_converged : bool
        Stop when the MAS has converged (module docstring) instead of at ``t_end``.
    mas_tolerance : float
        Convergence tolerance of the MAS (V/u) for ``until_converged``.
    method : str
        "sbdf2" (default) or a scipy ``solve_ivp`` method for the reference path.
    rtol, atol : float
        Tolerances of the scipy path.
    initial_state : dict, optional
        {"q": (x1, y1, phi_1..N), "v": rates}; default: at rest in the intrinsic shape.
    ends : {"free", "periodic"}
        Free ends (33), the default, or periodic ends (App. B.2) for uniform rods; the periodic
        rod is integrated with a scipy method (``method="DOP853"`` if "sbdf2" was given) and the
        activation is evaluated at the N joints s = h..l.
    prescribed_shape : {"sine", "sine-of-curvature", "square-wave"}, optional
        Sect. 4.1: the shape is prescribed (amplitude B, one wave per body length, travelling at
        u = f l) and only the translation is solved, eqs. (88)-(89); see anguilla.prescribed.
        Elasticity, damping and activation then play no part; RK4 at the step ``dt``. Here
        ``initial_state`` may be {"com_velocity": (vx, vy)} to start the rod moving.

    Raises
    ------
    ValueError
        For invalid input, before any work, naming the parameter, its value and the range.
    SimulationError
        If the run fails; ``error.result`` holds the samples computed until then.
    """
    body = bodymod.make_body(length=length, n_links=n_links, radius=radius, height=height,
                             taper=taper, circular=circular, density=density,
                             youngs_modulus=youngs_modulus,
                             damping_coefficient=damping_coefficient, damping=damping)
    validation.boolean("softening", softening)
    muscle_arm = validation.real("muscle_arm", muscle_arm, 0.0, 1.0, low_open=True)
    mean_curvature = validation.real("mean_curvature", mean_curvature)
    if callable(activation):
        curvature = activation if hasattr(activation, "prepare") else act.CallableCurvature(activation)
        wave_speed = getattr(curvature, "wave_speed", None) or float(frequency) * length / float(wavelengths)
    else:
        curvature = act.sine_activation(amplitude, body, variant=activation, wavelengths=wavelengths,
                                        frequency=frequency, mean_curvature=mean_curvature,
                                        reference_modulus=reference_modulus)
        wave_speed = curvature.wave_speed
    frequency = validation.real("frequency", getattr(curvature, "frequency", None) or frequency,
                                0.0, low_open=True)
    if fluid is True:
        law = taylor_drag_law(body, validation.real("fluid_density", fluid_density, 0.0, low_open=True),
                              validation.real("viscosity", viscosity, 0.0, low_open=True),
                              validation.real("normal_coefficient", normal_coefficient, 0.0))
    elif fluid is False or fluid is None:
        law = None
    elif callable(fluid):
        law = fluid
    else:
        raise ValueError(f"fluid = {fluid!r} must be True, False or a force law "
                         "law(x, y, vx, vy, phi, t) -> (Wx, Wy)")
    t_end = validation.real("t_end", t_end, 0.0, 1.0e5, low_open=True)
    dt = validation.real("dt", dt, 0.0, 0.1, low_open=True)
    output_interval = validation.real("output_interval", output_interval, dt, t_end)
    sample_every = int(round(output_interval / dt))
    if abs(sample_every * dt - output_interval) > 1e-9 * output_interval:
        raise ValueError(f"output_interval = {output_interval!r} must be a multiple of dt = {dt!r}")
    validation.boolean("until_converged", until_converged)
    mas_tolerance = validation.real("mas_tolerance", mas_tolerance, 0.0, 1.0, low_open=True)
    validation.choice("method", method, ("sbdf2",) + SCIPY_METHODS)
    rtol = validation.real("rtol", rtol, 1e-14, 1.0)
    atol = validation.real("atol", atol, 0.0, 1.0, low_open=True)
    q0, v0 = _initial_state(body, curvature, None if prescribed_shape else initial_state)
    period = 1.0 / frequency
    params = dict(amplitude=amplitude, n_links=n_links, youngs_modulus=youngs_modulus, taper=taper,
                  circular=circular, activation=activation if isinstance(activation, str) else "callable",
                  mean_curvature=mean_curvature, fluid=fluid if isinstance(fluid, bool) else "callable",
                  t_end=t_end, dt=dt, method=method, length=length, radius=radius, frequency=frequency,
                  softening=softening)

    def make_result(t, q, v, complete=True):
        return SimulationResult(t, q[:, 0], q[:, 1], q[:, 2:], v[:, 0], v[:, 1], v[:, 2:], body,
                                curvature, law, period, wave_speed, params, complete)

    if prescribed_shape is not None:
        from anguilla import prescribed

        profile = prescribed.Profile(prescribed_shape, amplitude, length)
        params["prescribed_shape"] = prescribed_shape
        v0 = (0.0, 0.0)
        if initial_state is not None:
            v0 = validation.real_array("initial_state['com_velocity']",
                                       initial_state.get("com_velocity", (0.0, 0.0)))
            if v0.shape != (2,):
                raise ValueError("initial_state['com_velocity'] must be a pair (vx, vy) in m/s")
        t, q, v = prescribed.simulate_prescribed(body, profile, frequency * length, law, t_end, dt,
                                                 sample_every, v0)
        return SimulationResult(t, q[:, 0], q[:, 1], q[:, 2:], v[:, 0], v[:, 1], v[:, 2:], body,
                                curvature, law, period, frequency * length, params, True)
    validation.choice("ends", ends, ("free", "periodic"))
    if softening and (method != "sbdf2" or ends != "free" or (law is not None and not hasattr(law, "taylor"))):
        raise ValueError("softening = True is supported with method = 'sbdf2', free ends and "
                         "Taylor's drag or no fluid")
    if ends == "periodic":
        if taper != 0.0 or not body.uniform:
            raise ValueError(f"ends = 'periodic' needs a uniform rod; taper = {taper!r} must be 0")
        return _run_scipy(body, curvature, law, q0, v0, t_end, output_interval,
                          "DOP853" if method == "sbdf2" else method, rtol, atol, make_result,
                          periodic=True)
    if method != "sbdf2":
        return _run_scipy(body, curvature, law, q0, v0, t_end, output_interval, method, rtol, atol,
                          make_result)
    # the kernel multiplies this softening fraction per unit |kappa| by |kappa| at every step
    soft = (muscle.softening_fraction(1.0, body.b_joints, body.h, muscle_arm) if softening
            else np.zeros(n_links - 1))
    runner = _SBDF2(body, curvature, law, dt, soft)
    chunk = t_end if not until_converged else period
    t_all, q_all, v_all = [np.array([0.0])], [q0[None]], [v0[None]]
    state = (q0, v0, q0, v0, False, 0.0)
    checks = []
    while True:
        remaining = t_end - state[5]
        n_steps = int(round(min(chunk, remaining) / dt))
        n_steps -= n_steps % sample_every
        if n_steps <= 0:
            break
        t, q, v, status, state = runner.advance(state, n_steps, sample_every)
        t_all.append(t[1:])
        q_all.append(q[1:])
        v_all.append(v[1:])
        if status != 0:
            res = make_result(np.concatenate(t_all), np.concatenate(q_all), np.concatenate(v_all), False)
            if status == 2:
                raise SimulationError(f"with softening the bending stiffness became <= 0 near t = "
                                      f"{res.t[-1]:.4f} s (h^2 |kappa| / (4 alpha b) >= 1: use more "
                                      "links or a smaller amplitude); the partial result is in .result", res)
            raise SimulationError(f"the state became non-finite near t = {res.t[-1]:.4f} s "
                                  "(try a smaller dt); the partial result is in .result", res)
        if not until_converged:
            continue
        res = make_result(np.concatenate(t_all), np.concatenate(q_all), np.concatenate(v_all))
        checks.append(res.mas)
        if len(checks) >= 3 and np.isfinite(checks[-3]) and \
                max(checks[-3:]) - min(checks[-3:]) < mas_tolerance:
            return res
    return make_result(np.concatenate(t_all), np.concatenate(q_all), np.concatenate(v_all))


class _SBDF2:
    """The compiled SBDF2 loop for Taylor's drag or no fluid; a Python loop for other laws."""

    def __init__(self, body, curvature, law, dt, soft=None):
        from anguilla import _kernels

        self.soft = np.zeros(body.n_links - 1) if soft is None else np.asarray(soft, float)
        self.k = _kernels
        self.body, self.curvature, self.law, self.dt = body, curvature, law, dt
        self.kappa = curvature.prepare(body.s_joints)
        taylor_params = getattr(law, "taylor", None)
        self.compiled = law is None or taylor_params is not None
        self.taylor = taylor_params or (1.0e3, 1.0e-3, 1.0)

    def _kappa_spec(self, t0, n_steps):
        """Either the kappa0 grid for the compiled interpolation, or a table of kappa(t_j)."""
        empty = np.zeros(0)
        c = self.curvature
        if isinstance(c, act.SineCurvature):
            grid0, grid1 = c.grid()
            return (np.zeros((1, 1)), grid0, grid1, c.period_length, c.wave_speed,
                    np.ascontiguousarray(c.scale(self.body.s_joints)), c.mean_curvature)
        times = t0 + self.dt * np.arange(n_steps + 1)
        table = np.array([self.kappa(t)[0] for t in times])
        return table, empty, empty, 1.0, 0.0, np.ones(self.body.n_links - 1), 0.0

    def advance(self, state, n_steps, sample_every):
        q, v, qp, vp, has_prev, t0 = state
        b = self.body
        table, grid0, grid1, period_length, wave_speed, scale, mean = self._kappa_spec(t0, n_steps)
        n_out = n_steps // sample_every + 1
        t_out = np.zeros(n_out)
        q_out = np.zeros((n_out, b.n_links + 2))
        v_out = np.zeros((n_out, b.n_links + 2))
        if self.compiled:
            rho_f, mu, cn = self.taylor
            k, status, ql, vl, qpl, vpl = self.k.run(
                b.h, b.mass, b.inertia, b.EI, b.delta, b.a_nodes, self.law is not None,
                rho_f, mu, cn, self.dt, n_steps, sample_every, q, v, qp, vp, has_prev, t0, table,
                b.s_joints, grid0, grid1, period_length, wave_speed, scale, mean, self.soft,
                t_out, q_out, v_out)
        else:
            if grid0.size:  # the Python loop reads a table
                times = t0 + self.dt * np.arange(n_steps + 1)
                table = np.array([self.kappa(t)[0] for t in times])
            k, status, ql, vl, qpl, vpl = self._run_python(q, v, qp, vp, has_prev, t0, table,
                                                           n_steps, sample_every, t_out, q_out, v_out)
        new_state = (ql, vl, qpl, vpl, True, t0 + n_steps * self.dt)
        return t_out[:k], q_out[:k], v_out[:k], status, new_state

    def _run_python(self, q, v, qp, vp, has_prev, t0, table, n_steps, sample_every, t_out, q_out, v_out):
        b, dt, kern = self.body, self.dt, self.k
        n = b.n_links
        size = 3 * n - 2
        band = np.zeros((size, 2 * kern.BANDS + 1))
        rhs = np.zeros(size)
        vxn, vyn = np.zeros(n), np.zeros(n)
        t_out[0], q_out[0], v_out[0] = t0, q, v
        k = 1
        for step in range(n_steps):
            first = step == 0 and not has_prev
            if first:
                c, qs, vs, hv, hq = dt, q, v, v, q
            else:
                c = 2 * dt / 3
                qs, vs = 2 * q - qp, 2 * v - vp
                hv, hq = (4 * v - vp) / 3, (4 * q - qp) / 3
            x, y = rod.positions(b.h, qs[0], qs[1], qs[2:])
            vx, vy = rod.velocities(b.h, vs[0], vs[1], qs[2:], vs[2:])
            wx, wy = self.law(x, y, vx, vy, qs[2:], t0 + (step + 1) * dt)
            nvp = np.zeros(n)
            nvx, nvy = kern._sbdf_step(b.h, b.mass, b.inertia, b.EI, b.delta, c, np.sin(qs[2:]),
                                       np.cos(qs[2:]), vs[2:].copy(), hv[0], hv[1], hv[2:].copy(),
                                       hq[2:].copy(), table[step + 1], np.asarray(wx, float),
                                       np.asarray(wy, float), band, rhs, vxn, vyn, np.zeros(n),
                                       np.zeros(max(n - 1, 1)), nvp, np.zeros(n), np.zeros(n),
                                       np.zeros(max(n - 1, 1)))
            nv = np.concatenate([[nvx, nvy], nvp])
            nq = q + dt * nv if first else (4 * q - qp) / 3 + c * nv
            qp, vp, q, v = q, v, nq, nv
            if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
                return k, 1, q, v, qp, vp
            if (step + 1) % sample_every == 0:
                t_out[k], q_out[k], v_out[k] = t0 + (step + 1) * dt, q, v
                k += 1
        return k, 0, q, v, qp, vp


def _run_scipy(body, curvature, law, q0, v0, t_end, output_interval, method, rtol, atol, make_result,
               periodic=False):
    """Reference path: solve_ivp on y = (q, v), accelerations from the banded system."""
    n = body.n_links
    joints = body.h * np.arange(1, n + 1) if periodic else body.s_joints
    ev = curvature.prepare(joints)
    accel = rod.accelerations_periodic if periodic else rod.accelerations

    def rhs(t, y):
        q, v = y[: n + 2], y[n + 2:]
        ax, ay, aphi = accel(body, q[2:], v[2:], v[0], v[1], ev(t)[0], law, t)
        return np.concatenate([v, [ax, ay], aphi])

    t_eval = np.arange(0.0, t_end + 0.5 * output_interval, output_interval)
    t_eval = t_eval[t_eval <= t_end * (1 + 1e-12)]
    sol = integrate.solve_ivp(rhs, (0.0, t_eval[-1]), np.concatenate([q0, v0]), method=method,
                              t_eval=t_eval, rtol=rtol, atol=atol)
    y = sol.y.T
    res = make_result(sol.t, y[:, : n + 2], y[:, n + 2:], sol.success)
    if not sol.success:
        raise SimulationError(f"solve_ivp ({method}) failed: {sol.message}", res)
    return res
