"""Fluid models: the body force per unit length on each link (Sect. 2.2, eqs. 9-11).

A fluid model is any callable ``law(x, y, vx, vy, phi, t) -> (Wx, Wy)``: given the link
midpoints (m), their velocities (m/s), the link angles (rad) and the time (s), it returns the
force per unit length on each link (N/m), arrays of shape (N,). That is all a new model must
implement; :func:`anguilla.simulate` accepts one as ``fluid=law`` and integrates it with a fixed
step in Python (``dt=`` required), or with a scipy method.

The model of the paper, Taylor's resistive drag, is the frozen :class:`TaylorDrag`; because the
simulator recognises it *by type*, it runs in the compiled kernel (anguilla.rod._kernels), which takes
its constants from it. A second model (added mass, planned) will be another type here with its
own compiled path; the selection is by ``isinstance``, never by probing attributes.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from anguilla.theory import taylor
from anguilla.common import validation


@dataclass(frozen=True, eq=False)
class TaylorDrag:
    """Taylor's drag (9)-(11) at the link midpoints, for a body with drag radii ``radius``.

    Parameters (SI)
    ----------
    radius : ndarray
        a_i, m: the half-height of each link (the drag radius of the paper).
    fluid_density, viscosity, normal_coefficient : float
        rho_f (kg/m^3), mu (Pa s), C_N.
    """

    radius: np.ndarray = field(repr=False)
    fluid_density: float = 1.0e3
    viscosity: float = 1.0e-3
    normal_coefficient: float = 1.0

    @classmethod
    def for_body(cls, body, fluid_density=1.0e3, viscosity=1.0e-3, normal_coefficient=1.0):
        """The drag on ``body`` (an :class:`anguilla.rod.body.Body`), its constants checked."""
        return cls(np.asarray(body.a_nodes, float),
                   validation.real("fluid_density", fluid_density, 0.0, low_open=True),
                   validation.real("viscosity", viscosity, 0.0, low_open=True),
                   validation.real("normal_coefficient", normal_coefficient, 0.0))

    @property
    def constants(self):
        """(rho_f, mu, C_N), the arguments of the compiled drag (anguilla.rod._kernels.taylor_drag)."""
        return (self.fluid_density, self.viscosity, self.normal_coefficient)

    @property
    def taylor(self):
        """Deprecated alias of :attr:`constants` (the attribute the simulator used to probe)."""
        return self.constants

    def __call__(self, x, y, vx, vy, phi, t):
        c, s = np.cos(phi), np.sin(phi)
        f_n, f_t = taylor.drag_components(-s * vx + c * vy, c * vx + s * vy, self.radius,
                                          fluid_density=self.fluid_density,
                                          viscosity=self.viscosity,
                                          normal_coefficient=self.normal_coefficient)
        return f_n * s - f_t * c, -f_n * c - f_t * s
