"""Forcings: the external forces on the links, compiled, summed by the time-stepper.

A forcing is what the fluid (or anything else outside the body) does to the rod. The paper has
one, Taylor's resistive drag (Sect. 2.2, (9)-(11)); Lighthill's reactive (added-mass) model
(:mod:`anguilla.fluids.reactive`) is a second; a uniform current, :class:`UniformCurrent`, a third,
added here without any change to the stepper. Several forcings are summed.

The protocol
------------
A forcing is a Python object with

``kernel``
    an ``@numba.njit`` function of :data:`SIGNATURE`::

        kernel(t, x, y, vx, vy, sin_phi, cos_phi, phid, params, fx, fy, torque)

    Given the time ``t`` (s) and, at the N link midpoints, the positions ``x``, ``y`` (m), the
    velocities ``vx``, ``vy`` (m/s), the link angles (as ``sin_phi``, ``cos_phi``) and angular
    rates ``phid`` (rad/s) -- the state the step treats explicitly, extrapolated to ``t`` -- it
    *adds* its force on each link (N, not per length) to ``fx``, ``fy`` and its torque about each
    midpoint (N m) to ``torque``. It must keep nothing between calls and write nothing else.
``parameters(body)``
    its flat float64 ``params`` array.
``added_mass(body)``
    the added mass per length along each link's normal (kg/m, shape (N,)), which the stepper
    puts into the implicit solve (the reactive model's m_a), or None (the default).

A user's force law that is a Python callable runs on the reference path instead (fixed-step
Python SBDF2 or a scipy method; see :mod:`anguilla.fluids.resistive`).
"""
from __future__ import annotations

import numpy as np
from numba import njit, types

from anguilla.common import validation
from anguilla.rod import _kernels
from anguilla.rod._kernels import reactive_forces

__all__ = ["SIGNATURE", "Forcing", "TaylorDragForcing", "ReactiveForcing", "UniformCurrent", "NoForcing"]

_vec = types.float64[::1]
#: the numba signature of every forcing kernel (see the module docstring)
SIGNATURE = types.void(types.float64, _vec, _vec, _vec, _vec, _vec, _vec, _vec, _vec, _vec, _vec, _vec)


class Forcing(_kernels.CompiledPart):
    """Base class of forcings (the protocol is in the module docstring)."""

    kernel = None
    SIGNATURE = SIGNATURE

    def parameters(self, body):
        raise NotImplementedError

    def added_mass(self, body):
        return None



@njit(SIGNATURE, cache=True)
def no_force_kernel(t, x, y, vx, vy, sin_phi, cos_phi, phid, params, fx, fy, torque):
    """Nothing: the rod in vacuum."""
    return


class NoForcing(Forcing):
    """No external force (``simulate(fluid=False)``): the empty sum."""

    kernel = no_force_kernel

    def parameters(self, body):
        return np.zeros(0)


@njit(SIGNATURE, cache=True)
def taylor_drag_kernel(t, x, y, vx, vy, sin_phi, cos_phi, phid, params, fx, fy, torque):
    """Taylor's drag in still water. params: [h, rho_f, mu, C_N, radius (N)]."""
    _kernels.taylor_drag(vx, vy, sin_phi, cos_phi, params[0], params[4:], params[1], params[2], params[3], 0.0, 0.0,
                         fx, fy)


class TaylorDragForcing(Forcing):
    """The paper's fluid: Taylor's drag (9)-(11) at the link midpoints, from a :class:`anguilla.fluids.resistive.TaylorDrag`."""

    kernel = taylor_drag_kernel

    def __init__(self, drag):
        self.drag = drag

    def parameters(self, body):
        rho_f, mu, cn = self.drag.constants
        return np.concatenate([[body.h, rho_f, mu, cn], np.asarray(self.drag.radius, float)])


@njit(SIGNATURE, cache=True)
def current_kernel(t, x, y, vx, vy, sin_phi, cos_phi, phid, params, fx, fy, torque):
    """Taylor's drag in water moving uniformly. params: [h, rho_f, mu, C_N, U_x, U_y, radius (N)]."""
    _kernels.taylor_drag(vx, vy, sin_phi, cos_phi, params[0], params[6:], params[1], params[2], params[3], params[4],
                         params[5], fx, fy)


class UniformCurrent(Forcing):
    """Taylor's drag in water that moves uniformly at ``velocity`` (m/s; beyond the paper).

    The drag depends on the velocity relative to the water only, so a rod carried by the current
    swims as in still water, displaced by U t (Galilean invariance; tested). Use it instead of
    the still-water drag (``simulate(fluid=UniformCurrent(...))``).
    """

    kernel = current_kernel

    def __init__(self, drag, velocity):
        self.drag = drag
        self.velocity = validation.real_array("velocity", velocity)
        if self.velocity.shape != (2,):
            raise ValueError(f"velocity = {velocity!r} must be a pair (U_x, U_y) in m/s")

    def parameters(self, body):
        rho_f, mu, cn = self.drag.constants
        return np.concatenate([[body.h, rho_f, mu, cn, *self.velocity], np.asarray(self.drag.radius, float)])

    def __call__(self, x, y, vx, vy, phi, t):
        """The same force per unit length in numpy (N/m), for the reference paths and diagnostics."""
        return self.drag(x, y, np.asarray(vx) - self.velocity[0], np.asarray(vy) - self.velocity[1], phi, t)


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
    reactive_forces(params[0], params[1:], sin_phi, cos_phi, phid, vx, vy, gx, gy, gq)
    for i in range(n):
        fx[i] += gx[i]
        fy[i] += gy[i]
        torque[i] += gq[i]


class ReactiveForcing(Forcing):
    """Lighthill's reactive model on the links, from an :class:`anguilla.fluids.reactive.LinkModel`."""

    kernel = reactive_kernel

    def __init__(self, links):
        self.links = links

    def parameters(self, body):
        return np.concatenate([[body.h], np.asarray(self.links.mass_per_length, float)])

    def added_mass(self, body):
        return np.asarray(self.links.mass_per_length, float)
