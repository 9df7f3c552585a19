"""Forcings: the external forces on the links -- the fluid's seam of the simulator.

A forcing is what the fluid (or anything else outside the body) does to the rod. The paper has
one, Taylor's resistive drag (Sect. 2.2, (9)-(11)), :class:`TaylorDragForcing`; Lighthill's reactive
(added-mass) model (:mod:`anguilla.fluids.reactive`), :class:`ReactiveForcing`, is a second; a uniform
current, :class:`UniformCurrent`, a third; a user's Python force law, :class:`ForceLaw`, a fourth.
Forcings are summed: ``simulate(hydrodynamics="resistive+reactive")`` runs Taylor's drag and the
reactive model together. The rod's mechanics, the simulator's routes and the energetics know forcings
only through this protocol and name no fluid model; the set-up builds the library's forcings from
``simulate``'s arguments, and the result's ``body_force`` and ``reactive`` are views of its forcings.

The protocol
------------
A forcing is an instance of a subclass of :class:`Forcing` with

``kernel``
    an ``@numba.njit`` function of :data:`SIGNATURE`, or None (then the run takes the reference
    routes: a fixed-step SBDF2 in Python or a scipy method)::

        kernel(t, x, y, vx, vy, sin_phi, cos_phi, phid, params, fx, fy, torque)

    Given the time ``t`` (s) and, at the N link midpoints, the positions ``x``, ``y`` (m), the
    velocities ``vx``, ``vy`` (m/s), the link angles (as ``sin_phi``, ``cos_phi``) and angular
    rates ``phid`` (rad/s) -- the state the step treats explicitly, extrapolated to ``t`` -- it
    *adds* its force on each link (N, not per length) to ``fx``, ``fy`` and its torque about each
    midpoint (N m) to ``torque``. It must keep nothing between calls and write nothing else.
``parameters(body)``
    its flat float64 ``params`` array (with a kernel).
``link_forces(body, t, x, y, vx, vy, phi, phid)``
    the kernel's numpy twin at one state: ``(fx, fy, torque)``, arrays (N,) in N and N m. The scipy
    reference route and the diagnostics use it; for a forcing with a kernel it must agree with the
    kernel to round-off.
``added_mass(body)``
    the added mass per length along each link's normal (kg/m, shape (N,)), which the routes put
    into the implicit solve (the reactive model's m_a), or None (the default).

and its energy terms, which :func:`anguilla.analysis.energetics.analyse` sums over the forcings of
a run (each over the samples, arrays (n_t, N) in, (n_t,) out):

``power(body, t, x, y, vx, vy, phi, phid)``
    the power of its forces on the body that is counted directly, W (default: the sum of
    ``link_forces`` . velocities, torques times rates);
``fluid_kinetic_energy(body, phi, phid, vx, vy)``
    the kinetic energy it stores in the fluid, J (default 0);
``wake_power(body, phi, phid, vx, vy)``
    the power it sheds into a wake, W, negative when energy leaves (default 0).

The energy balance of a run is dH/dt = sum(power) - damping + active + sum(wake power), H the
body's energy plus the fluid's kinetic energy. A forcing whose forces include accelerations (the
reactive model's added mass) counts its power through its kinetic energy and wake instead of
``power``. ``least_power(body, speed)`` (W) is Taylor's least rate of working where the forcing is
Taylor's drag (the efficiency's numerator), NaN otherwise (the default).

A worked example: resistive-force theory at zero Reynolds number, a drag linear in the velocity,
c_t along each link and c_n across it (N s/m^2), defined outside the library; it runs in the compiled
loop and on the scipy route (``tests/test_forcing.py`` runs this example as printed)::

    import numba, numpy as np, anguilla
    from anguilla.fluids import forcing

    @numba.njit(forcing.SIGNATURE)
    def linear_kernel(t, x, y, vx, vy, sin_phi, cos_phi, phid, params, fx, fy, torque):
        h, ct, cn = params[0], params[1], params[2]
        for i in range(vx.shape[0]):
            vt = cos_phi[i] * vx[i] + sin_phi[i] * vy[i]
            vn = -sin_phi[i] * vx[i] + cos_phi[i] * vy[i]
            fx[i] -= h * (ct * vt * cos_phi[i] - cn * vn * sin_phi[i])
            fy[i] -= h * (ct * vt * sin_phi[i] + cn * vn * cos_phi[i])

    class LinearDrag(forcing.Forcing):
        kernel = linear_kernel

        def __init__(self, tangential, normal):
            self.tangential, self.normal = tangential, normal

        def parameters(self, body):
            return np.array([body.h, self.tangential, self.normal])

        def link_forces(self, body, t, x, y, vx, vy, phi, phid):
            c, s = np.cos(phi), np.sin(phi)
            vt, vn = c * vx + s * vy, -s * vx + c * vy
            return (-body.h * (self.tangential * vt * c - self.normal * vn * s),
                    -body.h * (self.tangential * vt * s + self.normal * vn * c), np.zeros_like(vx))

    run = anguilla.simulate(fluid=LinearDrag(0.5, 1.0), n_links=20, t_end=1.0)
    print(f"MAS {run.mas:.3f}, energy balance closes to {abs(run.energetics().balance_residual):.0e}")

Units: SI throughout.
"""
from __future__ import annotations

import numpy as np
from numba import njit, types

from anguilla.common import validation
from anguilla.fluids import reactive, resistive
from anguilla.rod import _kernels
from anguilla.theory import taylor

__all__ = ["SIGNATURE", "Forcing", "TaylorDragForcing", "ReactiveForcing", "UniformCurrent", "ForceLaw",
           "NoForcing", "PerLengthLaw", "least_power", "total_link_forces", "total_added_mass"]

_vec = types.float64[::1]
#: the numba signature of every forcing kernel (see the module docstring)
SIGNATURE = types.void(types.float64, _vec, _vec, _vec, _vec, _vec, _vec, _vec, _vec, _vec, _vec, _vec)


class Forcing(_kernels.CompiledPart):
    """Base class of forcings (the protocol is in the module docstring)."""

    kernel = None
    SIGNATURE = SIGNATURE

    def parameters(self, body):
        raise NotImplementedError(f"{type(self).__name__} must define parameters(body), the flat float64 array "
                                  "its kernel reads (anguilla.fluids.forcing)")

    def link_forces(self, body, t, x, y, vx, vy, phi, phid):
        raise NotImplementedError(f"{type(self).__name__} must define link_forces(body, t, x, y, vx, vy, phi, phid), "
                                  "its kernel's numpy twin (anguilla.fluids.forcing)")

    def added_mass(self, body):
        return None

    def power(self, body, t, x, y, vx, vy, phi, phid):
        """The power of the forces on the body over samples (n_t,), W: link forces . velocities."""
        out = np.zeros(len(t))
        for i in range(len(t)):
            fx, fy, torque = self.link_forces(body, t[i], x[i], y[i], vx[i], vy[i], phi[i], phid[i])
            out[i] = np.sum(fx * vx[i] + fy * vy[i] + torque * phid[i])
        return out

    def fluid_kinetic_energy(self, body, phi, phid, vx, vy):
        """The kinetic energy stored in the fluid over samples (n_t,), J (none by default)."""
        return np.zeros(np.shape(phi)[0])

    def wake_power(self, body, phi, phid, vx, vy):
        """The power shed into the wake over samples (n_t,), W (none by default)."""
        return np.zeros(np.shape(phi)[0])

    def least_power(self, body, speed):
        """Taylor's least rate of working at ``speed`` (W) where this is Taylor's drag; else NaN."""
        return float("nan")

    @property
    def compiled(self):
        """True if the forcing runs in the compiled loop (it has a kernel)."""
        return type(self).kernel is not None

    def check(self, body):
        """Refuse, with a ValueError naming it, a forcing that does not fit ``body`` (before any work).

        The default checks what the protocol promises: with a kernel, ``parameters(body)`` is a 1-D
        array of finite numbers; ``added_mass(body)`` is None or N finite numbers >= 0. A subclass adds
        its own checks (and calls this one).
        """
        name = type(self).__name__
        if self.compiled:
            try:
                params = np.asarray(self.parameters(body), dtype=float)
            except NotImplementedError as error:
                raise ValueError(str(error)) from None
            except (TypeError, ValueError) as error:
                raise ValueError(f"{name}.parameters(body) must return an array of numbers: {error}") from None
            if params.ndim != 1 or not np.all(np.isfinite(params)):
                raise ValueError(f"{name}.parameters(body) must return a 1-D array of finite numbers, "
                                 f"not shape {params.shape}" + ("" if params.ndim != 1 else " with non-finite values"))
        mass = self.added_mass(body)
        if mass is not None:
            mass = np.asarray(mass, dtype=float)
            if mass.shape != (body.n_links,):
                raise ValueError(f"{name}.added_mass(body) must be None or {body.n_links} finite numbers >= 0 "
                                 f"(kg/m, one per link), not shape {mass.shape}")
            if not np.all(np.isfinite(mass)) or np.any(mass < 0):
                raise ValueError(f"{name}.added_mass(body) must be None or {body.n_links} finite numbers >= 0 "
                                 "(kg/m, one per link): it has negative or non-finite values")


def total_link_forces(forcings, body, t, x, y, vx, vy, phi, phid):
    """The summed ``link_forces`` of ``forcings`` at one state, (fx, fy, torque) in N, N, N m."""
    fx, fy, torque = np.zeros(body.n_links), np.zeros(body.n_links), np.zeros(body.n_links)
    for forcing in forcings:
        gx, gy, gq = forcing.link_forces(body, t, x, y, vx, vy, phi, phid)
        fx, fy, torque = fx + gx, fy + gy, torque + gq
    return fx, fy, torque


def total_added_mass(forcings, body):
    """The summed added mass per length of ``forcings`` (kg/m, (N,)), or None if none has one."""
    masses = [m for m in (f.added_mass(body) for f in forcings) if m is not None]
    if not masses:
        return None
    return masses[0] if len(masses) == 1 else np.sum(masses, axis=0)


def least_power(body, forcings, speed):
    """Taylor's least rate of working (W) at ``speed`` (m/s) for a run's ``forcings`` (a Forcing or several).

    The value of the one forcing that is Taylor's drag (:meth:`Forcing.least_power`); NaN if none is,
    or the speed is not positive. See :func:`anguilla.analysis.energetics.least_power`.
    """
    if not hasattr(body, "length") or not hasattr(body, "a_nodes"):
        raise ValueError(f"body = {body!r} must be an anguilla.rod.body.Body")
    speed = validation.real("speed", speed, 0.0)  # a negative speed is no swimming speed (it gave NaN)
    if forcings is None:
        forcings = ()
    elif isinstance(forcings, resistive.TaylorDrag):
        forcings = (TaylorDragForcing(forcings),)  # Taylor's drag law itself, as before the forcings carried it
    elif isinstance(forcings, Forcing):
        forcings = (forcings,)
    elif not (isinstance(forcings, (tuple, list)) and all(isinstance(f, Forcing) for f in forcings)):
        raise ValueError(f"forcings = {forcings!r} must be a run's forcings (result.forcings), one Forcing, "
                         "a TaylorDrag or None")
    if not speed > 0:
        return float("nan")
    values = [v for v in (f.least_power(body, speed) for f in forcings) if np.isfinite(v)]
    return values[0] if len(values) == 1 else float("nan")


@njit(SIGNATURE, cache=True)
def no_force_kernel(t, x, y, vx, vy, sin_phi, cos_phi, phid, params, fx, fy, torque):
    """Nothing: the rod in vacuum."""
    return


class NoForcing(Forcing):
    """No external force (``simulate(fluid=False)``): the empty sum."""

    kernel = no_force_kernel

    def parameters(self, body):
        return np.zeros(0)

    def link_forces(self, body, t, x, y, vx, vy, phi, phid):
        zero = np.zeros(np.shape(vx))
        return zero, zero, zero


def _required(name, value, kind, example):
    """``value`` if it is a ``kind``; else a ValueError naming the parameter and how to build one."""
    if not isinstance(value, kind):
        raise ValueError(f"{name} = {value!r} must be an {kind.__module__}.{kind.__qualname__} (e.g. {example})")
    return value


def _check_drag_fits(forcing, body):
    """A drag built for another body (another number of links, another radius) would be read past its
    end by the kernel, or give that body's drag: refused."""
    radius = np.asarray(forcing.drag.radius, float)
    if radius.shape != (body.n_links,) or not np.allclose(radius, body.a_nodes, rtol=1e-12, atol=0.0):
        raise ValueError(f"{type(forcing).__name__}: its drag was built for another body ({radius.size} links, "
                         f"radius {radius.min():.4g}..{radius.max():.4g} m) than the rod it is given to "
                         f"({body.n_links} links, radius {np.min(body.a_nodes):.4g}..{np.max(body.a_nodes):.4g} m): "
                         "build it with anguilla.fluids.resistive.TaylorDrag.for_body(body) of the same body")


class PerLengthLaw(Forcing):
    """A forcing given as a force per unit length on each link, ``law(x, y, vx, vy, phi, t) -> (Wx, Wy)``
    (N/m): no torque about the midpoints. A subclass defines ``law``; the numpy twin and the power follow."""

    def law(self, x, y, vx, vy, phi, t):
        raise NotImplementedError(f"{type(self).__name__} must define law(x, y, vx, vy, phi, t) -> (Wx, Wy)")

    def link_forces(self, body, t, x, y, vx, vy, phi, phid):
        wx, wy = self.law(x, y, vx, vy, phi, t)
        return body.h * np.asarray(wx, float), body.h * np.asarray(wy, float), np.zeros(np.shape(vx))

    def power(self, body, t, x, y, vx, vy, phi, phid):
        # h sum(v . W) in the form the energetics always had (the samples' order of operations)
        forces = [self.law(x[i], y[i], vx[i], vy[i], phi[i], t[i]) for i in range(len(t))]
        wx = np.array([f[0] for f in forces])
        wy = np.array([f[1] for f in forces])
        return body.h * np.sum(vx * wx + vy * wy, axis=-1)


@njit(SIGNATURE, cache=True)
def taylor_drag_kernel(t, x, y, vx, vy, sin_phi, cos_phi, phid, params, fx, fy, torque):
    """Taylor's drag in still water. params: [h, rho_f, mu, C_N, radius (N)]."""
    _kernels.taylor_drag(vx, vy, sin_phi, cos_phi, params[0], params[4:], params[1], params[2], params[3], 0.0, 0.0,
                         fx, fy)


class TaylorDragForcing(PerLengthLaw):
    """The paper's fluid: Taylor's drag (9)-(11) at the link midpoints, from a :class:`anguilla.fluids.resistive.TaylorDrag`."""

    kernel = taylor_drag_kernel

    def __init__(self, drag):
        self.drag = _required("drag", drag, resistive.TaylorDrag, "TaylorDrag.for_body(body)")

    def parameters(self, body):
        rho_f, mu, cn = self.drag.constants
        return np.concatenate([[body.h, rho_f, mu, cn], np.asarray(self.drag.radius, float)])

    def law(self, x, y, vx, vy, phi, t):
        """The force per unit length (Wx, Wy), N/m, of the water on each link (the drag law itself)."""
        return self.drag(x, y, vx, vy, phi, t)

    def check(self, body):
        _check_drag_fits(self, body)
        super().check(body)

    def least_power(self, body, speed):
        """Least power (W) with which a travelling sine can drive Taylor's swimmer at ``speed`` (m/s).

        Taylor's least-work curve (Fig. 2, dashed) at K = C_N^2 R_V, R_V = 2 a rho_f V / mu, times
        rho_f a C_N V^3 per unit length, times the body length; a is the length-mean drag radius.
        """
        rho, mu, cn = self.drag.constants
        a = float(np.mean(self.drag.radius))
        K = cn**2 * 2 * a * rho * speed / mu
        curve = taylor.least_work_curve([K])
        return float(curve.power[0] * rho * a * cn * speed**3 * body.length)


@njit(SIGNATURE, cache=True)
def current_kernel(t, x, y, vx, vy, sin_phi, cos_phi, phid, params, fx, fy, torque):
    """Taylor's drag in water moving uniformly. params: [h, rho_f, mu, C_N, U_x, U_y, radius (N)]."""
    _kernels.taylor_drag(vx, vy, sin_phi, cos_phi, params[0], params[6:], params[1], params[2], params[3], params[4],
                         params[5], fx, fy)


class UniformCurrent(PerLengthLaw):
    """Taylor's drag in water that moves uniformly at ``velocity`` (m/s; beyond the paper).

    The drag depends on the velocity relative to the water only, so a rod carried by the current
    swims as in still water, displaced by U t (Galilean invariance; tested). Use it instead of
    the still-water drag (``simulate(fluid=UniformCurrent(...))``).
    """

    kernel = current_kernel

    def __init__(self, drag, velocity):
        self.drag = _required("drag", drag, resistive.TaylorDrag, "TaylorDrag.for_body(body)")
        self.velocity = validation.real_array("velocity", velocity)
        if self.velocity.shape != (2,):
            raise ValueError(f"velocity = {velocity!r} must be a pair (U_x, U_y) in m/s")

    def parameters(self, body):
        rho_f, mu, cn = self.drag.constants
        return np.concatenate([[body.h, rho_f, mu, cn, *self.velocity], np.asarray(self.drag.radius, float)])

    def check(self, body):
        _check_drag_fits(self, body)
        super().check(body)

    def law(self, x, y, vx, vy, phi, t):
        """The force per unit length (Wx, Wy), N/m, of the moving water on each link."""
        return self.drag(x, y, np.asarray(vx) - self.velocity[0], np.asarray(vy) - self.velocity[1], phi, t)

    __call__ = law  # a force law itself, as simulate(fluid=law) takes (the reference paths)


@njit(SIGNATURE, cache=True)
def reactive_kernel(t, x, y, vx, vy, sin_phi, cos_phi, phid, params, fx, fy, torque):
    """Lighthill's reactive forces, the explicit part (anguilla.fluids.reactive.LinkModel.forces).

    params: [h, m_a at the midpoints (N)]. The added inertia m_a h n n^T is
    not here: it is in the stepper's implicit solve (:meth:`ReactiveForcing.added_mass`).
    """
    n = sin_phi.shape[0]
    gx = np.zeros(n)
    gy = np.zeros(n)
    gq = np.zeros(n)
    _kernels.reactive_forces(params[0], params[1:], sin_phi, cos_phi, phid, vx, vy, gx, gy, gq)
    for i in range(n):
        fx[i] += gx[i]
        fy[i] += gy[i]
        torque[i] += gq[i]


class ReactiveForcing(Forcing):
    """Lighthill's reactive model on the links, from an :class:`anguilla.fluids.reactive.LinkModel`."""

    kernel = reactive_kernel

    def __init__(self, links):
        self.links = _required("links", links, reactive.LinkModel, "LinkModel.for_body(body)")

    def parameters(self, body):
        return np.concatenate([[body.h], np.asarray(self.links.mass_per_length, float)])

    def added_mass(self, body):
        return np.asarray(self.links.mass_per_length, float)

    def link_forces(self, body, t, x, y, vx, vy, phi, phid):
        return self.links.forces(phi, phid, vx, vy)

    def power(self, body, t, x, y, vx, vy, phi, phid):
        # its forces include the added inertia, -m_a h (a . n) n: their power on the body is exactly
        # -dT/dt + the wake's (anguilla.fluids.reactive.LinkModel), counted by the two terms below
        return np.zeros(len(t))

    def fluid_kinetic_energy(self, body, phi, phid, vx, vy):
        return self.links.kinetic_energy(phi, phid, vx, vy)

    def wake_power(self, body, phi, phid, vx, vy):
        return np.array([self.links.wake_power(phi[i], phid[i], vx[i], vy[i]) for i in range(len(phi))])


class ForceLaw(PerLengthLaw):
    """A Python force law ``law(x, y, vx, vy, phi, t) -> (Wx, Wy)`` (N/m per unit length) as a forcing.

    No kernel: a run with it takes the reference routes (a fixed-step SBDF2 in Python, ``dt=``, or a
    scipy method). ``simulate(fluid=law)`` wraps a callable in one.
    """

    def __init__(self, law):
        if not callable(law):
            raise ValueError(f"law = {law!r} must be callable law(x, y, vx, vy, phi, t) -> (Wx, Wy)")
        self.function = law

    def law(self, x, y, vx, vy, phi, t):
        return self.function(x, y, vx, vy, phi, t)

    def parameters(self, body):
        return np.zeros(0)

