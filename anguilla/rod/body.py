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

import dataclasses
from dataclasses import dataclass

import numpy as np

from anguilla.common import choices, validation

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
    #: the added-mass half-depth d at the midpoints, m: Lighthill's m_a = C_a rho_f pi d^2 (anguilla.fluids.reactive).
    #: The section's height a (the drag radius) unless a median fin makes the depth the water
    #: sees larger (see :func:`profile_body`); None: a_nodes.
    depth_nodes: np.ndarray = None
    #: what the body is (``"rod"``: the paper's, from :func:`make_body`; or a named body)
    name: str = "rod"
    #: where its profiles come from, and what is assumed (named bodies; empty for the paper's rod)
    source: str = ""

    def __post_init__(self):
        if self.depth_nodes is None:
            object.__setattr__(self, "depth_nodes", self.a_nodes)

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


#: the largest half-width (and half-height) of the rod's section, as a fraction of its length: a slender
#: rod is at least five times as long as it is wide (the paper's is twenty times)
MAX_RADIUS_FRACTION = 0.1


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
    # the model is a slender rod (Taylor's drag on a long cylinder, Sect. 2.2; Lighthill's slender body):
    # refused where the body is less than five times as long as it is wide (issue 35: radius = length ran)
    b0 = validation.real("radius", radius, 0.0, MAX_RADIUS_FRACTION * length, low_open=True)
    a0 = b0 if height is None else validation.real("height", height, 0.0, MAX_RADIUS_FRACTION * length, low_open=True)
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


def profile_body(s, half_width, *, length, half_height=None, depth=None, n_links=40, density=1.0e3,
                 youngs_modulus=0.7e6, damping_coefficient=DEFAULT_DAMPING_COEFFICIENT, damping=None,
                 name="profile", source=""):
    """Discretise a rod whose elliptic sections follow tabulated profiles (beyond the paper's taper).

    The profiles are interpolated linearly at the link midpoints (masses, inertias, drag radii,
    added mass) and at the joints (stiffness, damping), as :func:`make_body` evaluates its
    formulas there: A = pi a b, I = pi a b^3 / 4, EI = E I, delta = 2 b^2 delta_bar.

    Parameters
    ----------
    s : array_like
        Positions of the profile points as fractions of the length, increasing, from 0 (head)
        to 1 (tail).
    half_width : array_like
        b(s), m: the in-plane semi-axis (half the width seen from below), >= 0.
    length : float
        l, m.
    half_height : array_like, optional
        a(s), m: the semi-axis out of the swimming plane, the drag radius of Sect. 2.2 (default:
        ``half_width``, round sections).
    depth : array_like, optional
        d(s), m: the half-depth the water's added mass sees, m_a = C_a rho_f pi d^2
        (:mod:`anguilla.fluids.reactive`): the body's and its median fins' (default: ``half_height``). The
        fins add depth, not mass, stiffness or drag radius here.
    n_links, density, youngs_modulus, damping_coefficient, damping
        As :func:`make_body`.
    name, source : str
        What the body is, and where its profiles come from (kept on the :class:`Body`).
    """
    length = validation.real("length", length, 0.0, low_open=True)
    n = validation.integer("n_links", n_links, 2, 100_000)
    s = validation.real_array("s", s, 0.0, 1.0)
    if s.ndim != 1 or s.size < 2 or np.any(np.diff(s) <= 0) or s[0] != 0.0 or s[-1] != 1.0:
        raise ValueError(f"s must increase strictly from 0 (head) to 1 (tail), fractions of the length; got {s!r}")

    def profile(label, values):
        values = validation.real_array(label, values, 0.0)
        if values.shape != s.shape:
            raise ValueError(f"{label} must have one value per point of s ({s.size}); got shape {values.shape}")
        return values

    b_table = profile("half_width", half_width)
    a_table = b_table if half_height is None else profile("half_height", half_height)
    d_table = a_table if depth is None else profile("depth", depth)
    # the section's own added mass is rho pi a^2 (an ellipse moving along b): a fin can add depth, nothing removes it
    # (issue 35: a depth ten times below the height was accepted, a tenth of the section's added mass)
    shallow = np.flatnonzero(d_table < a_table)
    if shallow.size:
        k = int(shallow[0])
        raise ValueError(f"depth[{k}] = {float(d_table[k])!r} m is below the section's half-height "
                         f"{float(a_table[k])!r} m there (s = {s[k]:g} l): the added-mass depth is at least the "
                         "half-height (the section's own added mass; a median fin only adds to it): give depth >= "
                         "half_height, or None for the finless section")
    rho = validation.real("density", density, 0.0, low_open=True)
    E = validation.real("youngs_modulus", youngs_modulus, 0.0, low_open=True)
    h = length / n
    s_nodes = (np.arange(n) + 0.5) * h
    s_joints = np.arange(1, n) * h
    a_n, b_n, d_n = (np.interp(s_nodes / length, s, t) for t in (a_table, b_table, d_table))
    a_j, b_j = (np.interp(s_joints / length, s, t) for t in (a_table, b_table))
    for label, values, where in (("half_width", b_n, s_nodes), ("half_height", a_n, s_nodes),
                                 ("half_width", b_j, s_joints), ("half_height", a_j, s_joints)):
        if np.any(values <= 0.0):
            at = where[np.argmax(values <= 0.0)]
            raise ValueError(f"{label} is zero at s = {at:.4g} m (a link midpoint or joint at N = {n}): every link "
                             "needs a section; profiles may vanish only at the very ends")
    if damping is None:
        dbar = validation.real("damping_coefficient", damping_coefficient, 0.0)
        delta = 2.0 * b_j**2 * dbar
    elif callable(damping):
        delta = validation.real_array("damping(s)", np.broadcast_to(damping(s_joints), s_joints.shape), 0.0)
    else:
        delta = np.full(n - 1, validation.real("damping", damping, 0.0))
    area = np.pi * a_n * b_n
    second_moment = np.pi * a_n * b_n**3 / 4.0
    return Body(length, n, rho, E, s_nodes, s_joints, a_n, b_n, rho * area * h, rho * second_moment * h,
                E * np.pi * a_j * b_j**3 / 4.0, np.asarray(delta, float), b_j, depth_nodes=d_n,
                name=str(name), source=str(source))


def finned_depth(height, width, depth):
    """The added-mass half-depth of an elliptic section with thin median fins, m.

    A section of half-height ``height`` a (out of the swimming plane) and half-width ``width``
    b, with thin fins on its vertical axis out to the half-depth ``depth`` d >= a, moving
    sideways (along b, broadside to the fins), carries the added mass m_a = rho pi d_eff^2 per
    unit length (C_a = 1) with, exactly in two-dimensional potential flow,

        d_eff^2 = S^2 + 2 c^2 - 2 R^2 - a b,   R = (a + b)/2,   c^2 = (a^2 - b^2)/4,
        S = eta + R^2 / eta,   eta = (d + sqrt(d^2 - 4 c^2)) / 2.

    Derivation: z = zeta - c^2/zeta maps a circle of radius R onto the ellipse and the fins'
    tips to zeta = +-i eta; w = zeta - R^2/zeta maps that circle with fins onto a slit of
    half-length S. The flow broadside to the slit, U sqrt(w^2 + S^2) = U (z + mu/z + ...), gives
    mu = c^2 - R^2 + S^2/2, and Taylor's added-mass theorem m = 2 pi rho mu - rho pi a b. Limits,
    tested: no fin (d = a) gives rho pi a^2, the section's own; a round body gives Bryson's
    rho pi (d^2 - a^2 + a^4/d^2); a flat plate (b -> 0) gives the plate of half-height d,
    rho pi d^2; d >> a gives rho pi d^2. The simpler rho pi d^2 exceeds the round body's exact
    value by the factor 1 / (1 - x + x^2), x = a^2/d^2: by up to a third (at d = sqrt(2) a).
    """
    # checked (issue 35: a fin shallower than the body gave more than the finless depth, another shape NaN)
    a = validation.real_array("height", height, 0.0, low_open=True)
    b = validation.real_array("width", width, 0.0, low_open=True)
    d = validation.real_array("depth", depth, 0.0, low_open=True)
    try:
        a, b, d = np.broadcast_arrays(a, b, d)
    except ValueError:
        raise ValueError(f"height, width and depth must have one shape (or broadcast to one), not {np.shape(a)}, "
                         f"{np.shape(b)} and {np.shape(d)}") from None
    if np.any(d < a * (1.0 - 1e-12)):
        raise ValueError("depth must be at least the height (the fin's tip at or beyond the body's edge): "
                         f"depth {float(np.min(d - a)):+.3g} m from it at its shallowest")
    R = 0.5 * (a + b)
    c2 = 0.25 * (a**2 - b**2)
    eta = 0.5 * (d + np.sqrt(d**2 - 4.0 * c2))
    S = eta + R**2 / eta
    return np.sqrt(S**2 + 2.0 * c2 - 2.0 * R**2 - a * b)


#: the named bodies: what :func:`named_body` builds, and from which published width profile
NAMED_BODIES = dict(zip(choices.NAMED_BODIES, ("eel", "ammocoete", "ammocoete")))

#: what the named bodies assume, because no source we could read gives it (stated on every one)
NAMED_BODY_ASSUMPTIONS = ("the width is published (fishmechr's 'fishwidth'); the height (height_ratio times the "
                          "width) and the median fin's depth (fin_depth behind fin_start) are parameters, not "
                          "measured profiles; density, Young's modulus and damping are the paper's lamprey values")


#: what the juvenile lamprey assumes beyond NAMED_BODY_ASSUMPTIONS' height and fin (stated on the body)
JUVENILE_LAMPREY_ASSUMPTIONS = ("the width profile's shape is fishmechr's ammocoete's, scaled so that the body's mass is "
                                "a metamorphosing sea lamprey's for its length (the larval condition-factor thresholds "
                                "1.45-1.50 for metamorphosis, Holmes & Youson 1997, their mean taken; juveniles may be "
                                "lighter); E defaults to the geometric mean of a tenth of the hagfish "
                                "notochord's 4-8 MPa (Long et al. 2002: the whole body's is an order of magnitude lower), "
                                "no lamprey value having been found; damping as the paper's reading unless "
                                "with_loss_tangent is applied")


def juvenile_lamprey_data():
    """The juvenile sea lamprey's published numbers (``data/literature/lamprey-body.json``), SI.

    Returns a dict: ``length`` (m), ``condition_factor`` (low, high) in kg/m^3 (CF = 10^6 m[g] / L[mm]^3,
    in units of 10^-6 g/mm^3 = 1 kg/m^3: numerically mass / length^3 in kg and m), ``modulus_range`` (low, high) in Pa for the whole body
    (a tenth of the hagfish notochord's), ``loss_tangent`` (1 / the hagfish's amplification ratio).
    """
    from anguilla.common import published

    lit = published.literature("lamprey-body.json")["by_id"]
    notochord = lit["hagfish_notochord_modulus"]["value"]
    return {"length": float(lit["lamprey_juvenile_length"]["value"]),
            "condition_factor": tuple(float(v) for v in lit["lamprey_condition_factor"]["value"]),
            # "an order of magnitude greater than that of the whole body"
            "modulus_range": tuple(float(v) / 10.0 for v in notochord),
            "loss_tangent": 1.0 / float(lit["hagfish_amplification_ratio"]["value"])}


def with_loss_tangent(body, loss_tangent, frequency):
    """``body`` with the damping law delta = tan(phi) EI / (2 pi f): a constant loss tangent at ``frequency``.

    The alternative to the paper's reading delta = 2 b^2 delta_bar (docs/readings.md#damping): a
    viscoelastic material whose damping moment at the frequency f (Hz) is ``loss_tangent`` times its
    elastic moment, everywhere along the body (so delta varies like EI, as the paper's remark that
    damping varies like stiffness suggests). A free-free mode of angular frequency omega_n then
    decays at the rate delta omega_n^2 / (2 EI) = tan(phi) omega_n^2 / (4 pi f) (the stiffness-
    proportional damping of tests/test_linearised.py). Returns a new :class:`Body` (SI).
    """
    tan = validation.real("loss_tangent", loss_tangent, 0.0, 10.0)
    f = validation.real("frequency", frequency, 0.0, low_open=True)
    if not isinstance(body, Body):
        raise ValueError(f"body = {body!r} must be an anguilla.rod.body.Body")
    return dataclasses.replace(body, delta=tan * body.EI / (2.0 * np.pi * f),
                               source=(body.source + "; " if body.source else "")
                               + f"damping: loss tangent {tan:g} at {f:g} Hz (delta = tan EI / 2 pi f)")


def named_body(name, *, length=None, n_links=40, height_ratio=1.0, fin_depth=0.0, fin_start=0.5, density=1.0e3,
               youngs_modulus=None, damping_coefficient=DEFAULT_DAMPING_COEFFICIENT, damping=None,
               condition_factor=None):
    """An anguilliform body whose width along it is a published measurement (beyond the paper).

    ``"american-eel"`` (*Anguilla rostrata*) and ``"sea-lamprey-ammocoete"`` (*Petromyzon
    marinus*, fishmechr's ``ammowidth``, a larva's profile) take their width profiles from fishmechr's dataset ``fishwidth``
    (:func:`anguilla.common.published.body_widths`; 20 points, the width as a fraction of the length: the
    eel's widest, 0.050 L, just behind the head, 0.018 L at the snout, tapering to a point; the
    ammocoete's nearly uniform, 0.016-0.019 L over the front half, also to a point). The source
    gives no height, depth or median-fin profile and no mass, so those are parameters, not data:

    - the half-height a (out of the swimming plane; the drag radius of Sect. 2.2, and with the
      width the section's mass and stiffness) is ``height_ratio`` times the half-width b
      (default 1: round sections, as fishmechr assumes when it estimates a mass centre from the
      width alone);
    - behind ``fin_start`` (a fraction of the length) a thin median fin reaches out to the
      half-depth ``fin_depth`` l, body and fin together (``fin_depth`` a fraction of the length;
      default 0: no fin). It counts only where it reaches beyond the body's half-height a (so a
      shallow fin acts only toward the thin tail), and it is cut square at the tail, where it
      keeps its depth. The section's added mass is then that of an ellipse with thin fins,
      exact in potential flow (:func:`finned_depth`; ``Body.depth_nodes`` holds the half-depth
      d_eff with m_a = C_a rho_f pi d_eff^2). The fin adds added mass only: no mass, stiffness,
      drag radius, or the skin drag of its area.

    The width tapers to a point, so without a fin the tail sheds no momentum (Lighthill's tail
    term vanishes with m_a(l)). Notebooks 5.3 and 5.4 vary the height and the fin to show how
    much each conclusion depends on them.

    The widths are fishmechr's, given there for estimating a mass centre (where their scale
    cancels); at round sections the ammocoete profile's mass for its length is 7 % of adult sea
    lampreys' (notebook 5.3): it is a larva's, and slender.

    ``"juvenile-sea-lamprey"``: a 14 cm juvenile, the size of those of the viscosity experiment
    (Tytell et al. 2023), with the ammocoete profile's *shape* scaled so that its mass is a
    metamorphosing sea lamprey's for its length, ``condition_factor`` CF times l^3 (CF = 10^6 m[g] /
    L[mm]^3, numerically kg/m^3; default the mean of Holmes & Youson's thresholds 1.45-1.50 for larvae
    about to metamorphose, not measured juveniles, which lose mass in metamorphosis; 4.0 g at 14 cm), at the given ``height_ratio``; and E by default 0.57 MPa, the geometric mean of 0.4-0.8
    MPa, a tenth of the hagfish notochord's modulus (Long et al. 2002; no lamprey value was found):
    :func:`juvenile_lamprey_data`, ``data/literature/lamprey-body.json``.

    Parameters (SI)
    ----------
    name : {"american-eel", "sea-lamprey-ammocoete", "juvenile-sea-lamprey"}
    length : float, optional
        l, m (default 0.2: the eels of Tytell & Lauder 2004 and the paper's lamprey, p. 849; 0.14
        for the juvenile lamprey).
    height_ratio : float
        a / b, in (0, 5] (default 1).
    fin_depth : float
        Half-depth of body and median fin together behind ``fin_start``, a fraction of the
        length, in [0, 0.1] (default 0).
    fin_start : float
        Where the median fin begins, a fraction of the length, in [0, 1) (default 0.5).
    condition_factor : float, optional
        The juvenile lamprey's mass over its length cubed, kg/m^3, in [0.5, 3] (default 1.475);
        refused for the other bodies, whose scale is the published width's.
    youngs_modulus : float, optional
        E, Pa (default 0.7e6, the paper's; 0.57e6 for the juvenile lamprey).
    n_links, density, damping_coefficient, damping
        As :func:`make_body` (the paper's lamprey values by default: an assumption for the eel).
    """
    from anguilla.common import published

    if not isinstance(name, str) or name not in NAMED_BODIES:
        raise ValueError(f"name = {name!r} is not a named body; choose one of {sorted(NAMED_BODIES)}")
    juvenile = name == "juvenile-sea-lamprey"
    data = juvenile_lamprey_data() if juvenile else None
    if length is None:
        length = data["length"] if juvenile else 0.2
    length = validation.real("length", length, 0.0, low_open=True)
    if youngs_modulus is None:
        youngs_modulus = float(np.sqrt(np.prod(data["modulus_range"]))) if juvenile else 0.7e6
    ratio = validation.real("height_ratio", height_ratio, 0.0, 5.0, low_open=True)
    fin = validation.real("fin_depth", fin_depth, 0.0, 0.1)
    start = validation.real("fin_start", fin_start, 0.0, 1.0, high_open=True)
    if condition_factor is not None and not juvenile:
        raise ValueError(f"condition_factor = {condition_factor!r} applies only to 'juvenile-sea-lamprey': the "
                         f"scale of {name!r} is its published width's")
    widths = published.body_widths()
    s = widths["s"]
    b = 0.5 * widths[NAMED_BODIES[name]] * length  # the published width is a diameter
    assumed = NAMED_BODY_ASSUMPTIONS + ("; " + JUVENILE_LAMPREY_ASSUMPTIONS if juvenile else "")

    def build(half_width):
        return profile_body(s, half_width, length=length, half_height=ratio * half_width,
                            n_links=n_links, density=density, youngs_modulus=youngs_modulus,
                            damping_coefficient=damping_coefficient, damping=damping, name=name,
                            source=f"width: {widths['source']}; assumed: {assumed} "
                                   f"(height_ratio = {ratio:g}, fin_depth = {fin:g} l behind {start:g} l)")

    body = build(b)
    if juvenile:
        cf = (float(np.mean(data["condition_factor"])) if condition_factor is None
              else validation.real("condition_factor", condition_factor, 0.5, 3.0))
        # mass ~ width^2 at a fixed height ratio: scaled so that the discretised body's mass is CF l^3
        body = build(b * np.sqrt(cf * length**3 / body.total_mass))
    # the fin's depth steps up at fin_start: set at the link midpoints, not interpolated between table points;
    # it counts where it reaches beyond the body's own half-height, with the finned section's added mass
    finned = (body.s_nodes >= start * length) & (fin * length > body.a_nodes)
    depth = body.a_nodes.copy()
    if finned.any():
        depth[finned] = finned_depth(body.a_nodes[finned], body.b_nodes[finned], fin * length)
    return dataclasses.replace(body, depth_nodes=depth)
