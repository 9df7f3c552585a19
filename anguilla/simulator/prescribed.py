"""Rods with prescribed shapes (Sect. 4.1): only the translation is solved, eqs. (88)-(89).

The tangent angle is a travelling wave of a fixed profile, phi(s, t) = Phi(s - u t), with Phi
periodic in arc length with period l (one wave per body length) and of zero mean, so that, as
in the paper, the symmetry of the shape makes the net torque vanish on average and the
orientation is not solved for. Three profiles (Fig. 7, Fig. 8), each scaled so that the
centreline's lateral half-amplitude is B:

- ``"sine"``: the sine y = B sin(2 pi x / lambda) itself (Taylor's shape, eq. 12);
- ``"sine-of-curvature"``: kappa = K sin(2 pi zeta / l), Phi = -(K l / 2 pi) cos(2 pi zeta / l);
- ``"square-wave"``: kappa = K sign(sin(2 pi zeta / l)), Phi a triangle wave.

Summing (29)-(30) over the links, (88)-(89) are the momentum balance of the whole rod,
m dV/dt = sum h W_i, V the mass-centre velocity. We integrate it in that form (state: mass
centre and its velocity), which needs only phi and phid, not phidd: the square wave's phidd is
a train of impulses. The midpoint velocities are V plus the known velocities relative to the
mass centre. Classical RK4 at a fixed step (the translation is not stiff).
"""
from __future__ import annotations

import numpy as np

from anguilla.rod import _kernels, mechanics
from anguilla.fluids import forcing as forcing_models
from anguilla.shapes.profiles import Profile, SHAPES  # noqa: F401  (the shapes this route runs)

def simulate_prescribed(body, profile, wave_speed, forcings, t_end, dt, sample_every,
                        com_velocity=(0.0, 0.0)):
    """Integrate (88)-(89) for the prescribed travelling shape; returns t, q, v arrays.

    q and v are the reduced coordinates (x1, y1, phi...) and rates of Appendix B, so that the
    result object is the same as for the free rod. The run starts with the mass centre at the
    origin moving at ``com_velocity`` (m/s; default at rest). ``forcings``: those of the run
    (anguilla.fluids.forcing), each a force per unit length (:class:`~anguilla.fluids.forcing.PerLengthLaw`).
    Taylor's drag alone or no fluid runs in the compiled RK4 loop (anguilla.rod._kernels.run_prescribed,
    whose drag is Taylor's); another force law in numpy.
    """
    laws = []
    for forcing in forcings:
        if not isinstance(forcing, forcing_models.PerLengthLaw):
            raise ValueError(f"a prescribed shape takes forces per unit length (PerLengthLaw), not "
                             f"{type(forcing).__name__}")
        laws.append(forcing.law)
    compiled = not forcings or (len(forcings) == 1 and isinstance(forcings[0], forcing_models.TaylorDragForcing))
    h = body.h
    m = body.mass
    M = m.sum()
    s = body.s_nodes
    evaluate = profile.prepare(s)
    n_steps = int(round(t_end / dt))
    n_out = n_steps // sample_every + 1
    if compiled:
        rho_f, mu, cn = forcings[0].drag.constants if forcings else (1.0e3, 1.0e-3, 1.0)
        g0, g1, g2 = profile.grid()
        t_out = np.zeros(n_out)
        X_out = np.zeros((n_out, 2))
        V_out = np.zeros((n_out, 2))
        rod = _kernels.PrescribedRod(float(h), np.asarray(m, float), np.asarray(body.a_nodes, float), s)
        drag = _kernels.Drag(bool(forcings), float(rho_f), float(mu), float(cn))
        shape = _kernels.TravellingShape(g0, g1, g2, float(profile.length), float(wave_speed))
        k = _kernels.run_prescribed(rod, drag, shape, dt, n_steps, sample_every, np.asarray(com_velocity, float),
                                    t_out, X_out, V_out)
        t_out, X_out, V_out = t_out[:k], X_out[:k], V_out[:k]
    else:
        t_out, X_out, V_out = _rk4_numpy(body, evaluate, wave_speed, _summed(laws), dt, n_steps,
                                         sample_every, com_velocity)
    # reduced coordinates at the samples
    q = np.zeros((len(t_out), body.n_links + 2))
    v = np.zeros_like(q)
    for j, t in enumerate(t_out):
        phi, dphi = evaluate(wave_speed * t)
        phid = -wave_speed * dphi
        x, y = mechanics.positions(h, 0.0, 0.0, phi)
        vx, vy = mechanics.velocities(h, 0.0, 0.0, phi, phid)
        q[j, :2] = X_out[j] + (x[0] - x @ m / M, y[0] - y @ m / M)
        q[j, 2:] = phi
        v[j, :2] = V_out[j] + (vx[0] - vx @ m / M, vy[0] - vy @ m / M)
        v[j, 2:] = phid
    return t_out, q, v


def _summed(laws):
    """One force-per-length law, the sum of ``laws``."""
    if len(laws) == 1:
        return laws[0]

    def law(x, y, vx, vy, phi, t):
        parts = [f(x, y, vx, vy, phi, t) for f in laws]
        return sum(p[0] for p in parts), sum(p[1] for p in parts)
    return law


def _rk4_numpy(body, evaluate, wave_speed, body_force, dt, n_steps, sample_every, com_velocity):
    """The same RK4 on the mass centre in numpy, for user force laws."""
    h, m = body.h, body.mass
    M = m.sum()

    def accel(t, V):
        phi, dphi = evaluate(wave_speed * t)
        phid = -wave_speed * dphi
        x, y = mechanics.positions(h, 0.0, 0.0, phi)
        vx, vy = mechanics.velocities(h, 0.0, 0.0, phi, phid)
        wx, wy = body_force(x - x @ m / M, y - y @ m / M, vx - vx @ m / M + V[0],
                            vy - vy @ m / M + V[1], phi, t)
        return np.array([h * np.sum(wx), h * np.sum(wy)]) / M

    n_out = n_steps // sample_every + 1
    t_out = np.zeros(n_out)
    X_out = np.zeros((n_out, 2))
    V_out = np.zeros((n_out, 2))
    X = np.zeros(2)
    V = np.array(com_velocity, dtype=float)
    V_out[0] = V
    k = 1
    for step in range(n_steps):
        t = step * dt
        a1 = accel(t, V)
        a2 = accel(t + dt / 2, V + dt / 2 * a1)
        a3 = accel(t + dt / 2, V + dt / 2 * a2)
        a4 = accel(t + dt, V + dt * a3)
        X = X + dt * V + dt * dt / 6 * (a1 + a2 + a3)
        V = V + dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        if (step + 1) % sample_every == 0:
            t_out[k], X_out[k], V_out[k] = t + dt, X, V
            k += 1
    return t_out[:k], X_out[:k], V_out[:k]
