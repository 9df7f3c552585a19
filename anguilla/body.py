"""The rod's body: geometry, material and their discretisation into N links (Sects. 2.1, 3.1, 4).

Links i = 1..N of length h = l/N; the node (x_i, y_i) of link i is its midpoint, at arc length
s = (i - 1/2) h, and joint i (between links i and i+1) is at s = i h (Fig. 4, eq. 28). Masses
and rotary inertias are evaluated at link midpoints, m_i = rho A h and J_i = rho I h (29)-(31);
the bending stiffness EI and damping delta of the joint moment (32) at the joints.

Cross-section: an ellipse with semi-axes a (height, out of the swimming plane, also the drag
radius of Sect. 2.2) and b (width, in the plane): A = pi a b, I = pi a b^3 / 4. Taper
(Sect. 4.3.3): b(s) = b0 (1 - r s / l); ``circular=True`` keeps a = b along the body,
``circular=False`` keeps a at its head value a0 while b tapers.

Damping: the text's (43) does not balance dimensionally (docs/readings.md#damping). We read it as (50) does, in
the paper's code units: delta(s) = 2 b(s)^2 delta_bar, delta_bar = 1 g cm / ms = 0.01 N s, so
delta = 2e-6 N m^2 s for b = 1 cm. Pass ``damping_coefficient`` to change delta_bar, or
``damping`` (N m^2 s, a number or a callable of s) to set delta(s) directly.

All quantities SI.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from anguilla import validation

#: delta_bar of (43)/(50) read in SI (see the module docstring): 1 g cm / ms.
DEFAULT_DAMPING_COEFFICIENT = 1.0e-2  # N s


@dataclass(frozen=True)
class Body:
    """A discretised rod (SI units). Build with :func:`make_body`."""

    length: float  #: l, m
    n_links: int  #: N
    density: float  #: rho, kg/m^3
    youngs_modulus: float  #: E, Pa
    s_nodes: np.ndarray  #: link midpoints (i - 1/2) h, shape (N,)
    s_joints: np.ndarray  #: joints i h, i = 1..N-1, shape (N-1,)
    a_nodes: np.ndarray  #: height semi-axis a at the midpoints (drag radius), m
    b_nodes: np.ndarray  #: width semi-axis b at the midpoints, m
    mass: np.ndarray  #: m_i = rho A_i h, kg, shape (N,)
    inertia: np.ndarray  #: J_i = rho I_i h, kg m^2, shape (N,)
    EI: np.ndarray  #: bending stiffness at the joints, N m^2, shape (N-1,)
    delta: np.ndarray  #: damping at the joints, N m^2 s, shape (N-1,)
    b_joints: np.ndarray  #: b at the joints, m (for constant-activation curvature)

    @property
    def h(self):
        """Link length l/N, m."""
        return self.length / self.n_links

    @property
    def total_mass(self):
        return float(self.mass.sum())

    @property
    def uniform(self):
        """True if all links have the same mass, inertia and stiffness (needed for periodic ends)."""
        return (np.ptp(self.mass) <= 1e-12 * self.mass.max()
                and np.ptp(self.inertia) <= 1e-12 * self.inertia.max()
                and (self.EI.size == 0 or np.ptp(self.EI) <= 1e-12 * self.EI.max()))


def make_body(*, length=0.2, n_links=40, radius=0.01, height=None, taper=0.0, circular=True,
              density=1.0e3, youngs_modulus=0.7e6, damping_coefficient=DEFAULT_DAMPING_COEFFICIENT,
              damping=None):
    """Discretise a rod with the paper's geometry (Sect. 4 defaults: the base case of Sect. 4.3).

    Parameters
    ----------
    length : float
        l, m (default 0.2).
    n_links : int
        N >= 2 (default 40).
    radius : float
        b0, the width semi-axis at the head, m (default 0.01).
    height : float, optional
        a0, the height semi-axis at the head, m (default: ``radius``).
    taper : float
        r in b(s) = b0 (1 - r s/l), 0 <= r < 1 (default 0).
    circular : bool
        True: a(s) = b(s) * a0/b0 (a = b for the default height); False: a(s) = a0.
    density : float
        rho, kg/m^3 (default 1000).
    youngs_modulus : float
        E, Pa (default 0.7e6).
    damping_coefficient : float
        delta_bar, N s, in delta(s) = 2 b(s)^2 delta_bar (default 0.01; see module docstring).
    damping : float or callable, optional
        delta(s) in N m^2 s, overriding ``damping_coefficient``.
    """
    length = validation.real("length", length, 0.0, low_open=True)
    n = validation.integer("n_links", n_links, 2, 100_000)
    b0 = validation.real("radius", radius, 0.0, low_open=True)
    a0 = b0 if height is None else validation.real("height", height, 0.0, low_open=True)
    r = validation.real("taper", taper, 0.0, 1.0, high_open=True)
    circular = validation.boolean("circular", circular)
    rho = validation.real("density", density, 0.0, low_open=True)
    E = validation.real("youngs_modulus", youngs_modulus, 0.0, low_open=True)
    h = length / n
    s_nodes = (np.arange(n) + 0.5) * h
    s_joints = np.arange(1, n) * h

    def b_of(s):
        return b0 * (1.0 - r * s / length)

    def a_of(s):
        return a0 * b_of(s) / b0 if circular else np.full_like(s, a0)

    if damping is None:
        dbar = validation.real("damping_coefficient", damping_coefficient, 0.0)
        delta = 2.0 * b_of(s_joints) ** 2 * dbar
    elif callable(damping):
        delta = validation.real_array("damping(s)", np.broadcast_to(damping(s_joints), s_joints.shape), 0.0)
    else:
        delta = np.full(n - 1, validation.real("damping", damping, 0.0))
    a_n, b_n = a_of(s_nodes), b_of(s_nodes)
    a_j, b_j = a_of(s_joints), b_of(s_joints)
    area = np.pi * a_n * b_n
    second_moment = np.pi * a_n * b_n**3 / 4.0
    return Body(length, n, rho, E, s_nodes, s_joints, a_n, b_n, rho * area * h,
                rho * second_moment * h, E * np.pi * a_j * b_j**3 / 4.0, np.asarray(delta, float), b_j)
