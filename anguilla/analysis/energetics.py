"""Energetics of a swimming run over whole activation periods (beyond the paper).

The paper claims that taper brings "energy savings" (Sects. 4.3.3, 5) without computing an
energy; this module computes them from the same equations of motion. With H = kinetic + elastic
energy of the rod (see :mod:`anguilla.rod.mechanics`), the energy balance of Sect. 4.2 (eq. 35) reads

    dH/dt = P_fluid - D + P_active,

* P_fluid = integral of W . v ds (W the fluid force per unit length): the power of the fluid on
  the body, negative for drag. ``power_to_fluid`` is its mean with the sign turned, -<P_fluid>.
* D = sum_j delta_j (phid_{j+1} - phid_j)^2 / h >= 0: the power dissipated by the internal
  (viscoelastic) damping of (32).
* P_active = -sum_j h EI_j (kappa_j - kappa_pref,j) d(kappa_pref,j)/dt: the power of the
  active mechanism that moves the preferred curvature (Sect. 3.3), with the elastic energy
  1/2 EI (kappa - kappa_pref)^2 in H. For a moment drive (muscles on the rod,
  :mod:`anguilla.drives.muscles`) the balance is counted with the elastic energy 1/2 EI kappa^2 and
  P_active = sum_j h EI_j kappa_pref,j d(kappa_j)/dt. The two differ by the derivative of a
  periodic function, so their means over whole periods of steady swimming agree.
* ``positive_work`` and ``negative_work``: the muscles' work per period as muscle physiologists
  count it, force times shortening velocity -- the active moment EI kappa_pref times the bending
  rate at each joint, positive where the muscles shorten under load, negative where they are
  stretched while active, summed joint by joint over the window, for every drive. Their sum is
  the mean active power times the period to the time integration's accuracy (the parts are about
  65 times the net at the base case: 1e-3 at the default tolerance, measured). This reads the
  active moment as acting in parallel with the body's passive stiffness EI kappa, at the body's
  bending rate, as a work-loop experiment measures a muscle's work. Were the stiffness instead
  the muscles' series elasticity, the contractile element's power would be the mechanism's
  power above, whose parts are +26 / -6 mJ per period at the base case where the muscles' are
  about +-1.3 J: most of the muscles' work then bends the body's elasticity, which gives it
  back. The model does not say which architecture it stands for; the split depends on it.

Over whole periods in steady swimming the change of H is small and the mean active power equals
the power to the fluid plus the damping loss; ``balance_residual`` is what is left of the
balance (relative to the mean active power), a check of the sampling and of the integrator.
Integrals over the window use the trapezoidal rule on the output samples, which is spectrally
accurate for periodic integrands; motion faster than the sampling (an undamped rod without
fluid rings at its bending frequencies) needs a smaller ``output_interval`` of the run, and the
residual says so (base case: 9e-7 at the default 1 ms; undamped N = 10 rod in water: 1.4e-3
at 1 ms, 2e-5 at 0.25 ms).

Cost of transport and efficiency
--------------------------------
``cost_of_transport`` = <P_active> / (M U), J kg^-1 m^-1: the mechanical energy the activation
supplies per unit body mass and distance: the mechanical (not metabolic) form of the cost of
transport of Schmidt-Nielsen (1972, Science 177, 222-228).

``efficiency`` is Taylor's least-work efficiency: the least power with which *any* travelling
sine wave can drive Taylor's swimmer (same drag radius, fluid and C_N) at the run's speed U --
the dashed least-work curves of Fig. 2 (Taylor 1952, Proc. R. Soc. A 214, 158-183; Sect. 2.2;
:func:`anguilla.theory.taylor.least_work_curve`) -- over the power the run delivers to the fluid. It is
a comparison with Taylor's best infinite sine swimmer, not a bound: it is at most 1 only for an
infinite sine-wave body of uniform a (a finite prescribed sine at Taylor's least-work B/lambda
gives 0.89; a tapered body is measured against its length-mean radius a, and other waves or
recoiling bodies are not bounded by it). The usual efficiency of self-propelled resistive swimmers, the power to
tow the straight rigid body at U over the swimming power (Lighthill 1975, *Mathematical
Biofluiddynamics*; Schultz & Webb 2002, Integr. Comp. Biol. 42, 1018-1025), is degenerate for
Taylor's drag: its tangential force (eq. 9) is proportional to sqrt(|v_n|) and vanishes for a
straight body moving along its axis, so the towing power would be zero. (A body towed frozen in
its swimming shape gives ratios above 1, so it is no efficiency either.)
``efficiency_active`` divides the same least power by the mean active power, so it also
charges the internal damping.

Prescribed-shape runs (Sect. 4.1) have no elastic or active energy: the shape is moved by an
external mechanism whose power is the power to the fluid plus the change of kinetic energy;
``active_power`` is that power and the positive/negative work and damping are NaN. Runs with
softening (the stiffness then changes in time, so H has an extra term) and periodic ends are
refused with a clear error.

Reactive hydrodynamics (``simulate(hydrodynamics="reactive" or "resistive+reactive")``): the
water also carries kinetic energy T = sum 1/2 m_a h (w^2 + omega^2 h^2 / 12) and takes energy
into the wake at the tail (:class:`anguilla.fluids.reactive.LinkModel`): the balance is then
d(H + T)/dt = P_resistive - D + P_active + P_wake, with P_wake = 1/2 m_a u w^2 at the tail
(negative when the tail sheds energy). ``power_to_fluid`` is the work done on the water by
both models, -<P_resistive> + Delta T / duration - <P_wake>; ``fluid_kinetic_energy_change`` is
Delta T and ``wake_power`` = -<P_wake> (positive: shed into the wake).

All quantities SI: W (J/s), J, J kg^-1 m^-1; efficiencies dimensionless.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from anguilla.fluids import forcing
from anguilla.analysis import kinematics
from anguilla.rod import mechanics


@dataclass(frozen=True)
class Energetics:
    """Mean powers (W) and works (J per period) of a run over whole periods (SI units)."""

    periods: int  #: whole activation periods analysed
    window: tuple  #: (t0, t1), s
    swimming_speed: float  #: U, m/s, mean mass-centre speed over the window
    power_to_fluid: float  #: -<integral W . v ds>, W (positive: the body works on the fluid)
    active_power: float  #: <P_active>, W, mean power of the active moment (or of the prescribed mechanism)
    positive_work: float  #: active work done where the joint power is positive, J per period
    negative_work: float  #: active work absorbed where it is negative (<= 0), J per period
    damping_power: float  #: <D>, W, dissipated by internal damping
    kinetic_energy_change: float  #: K(t1) - K(t0), J
    elastic_energy_change: float  #: elastic energy at t1 minus at t0, J
    balance_residual: float  #: (dH - integral of dH/dt) / (integral of P_active), dimensionless
    least_power: float  #: Taylor's least power to swim at U (least-work curve of Fig. 2), W
    cost_of_transport: float  #: <P_active> / (M U), J kg^-1 m^-1
    efficiency: float  #: Taylor's least-work efficiency least_power / power_to_fluid
    efficiency_active: float  #: least_power / active_power
    fluid_kinetic_energy_change: float = 0.0  #: T(t1) - T(t0) of the reactive model, J (else 0)
    wake_power: float = 0.0  #: -<P_wake>, W, energy shed into the wake by the reactive model (else 0)

    def summary(self):
        """A few lines of text (mW, mJ)."""
        return "\n".join([
            f"over {self.periods} period(s): U = {self.swimming_speed * 100:.4g} cm/s; power to the fluid "
            f"{self.power_to_fluid * 1e3:.4g} mW, active {self.active_power * 1e3:.4g} mW, damping "
            f"{self.damping_power * 1e3:.4g} mW (balance residual {self.balance_residual:.1e})",
            f"muscles' work per period (force x shortening velocity) +{self.positive_work * 1e3:.4g} / "
            f"{self.negative_work * 1e3:.4g} mJ; "
            f"cost of transport {self.cost_of_transport:.4g} J/(kg m); efficiency (Taylor's "
            f"least work) {self.efficiency:.3g}, of the active power {self.efficiency_active:.3g}",
        ])


def _trapezoid_mean(t, f):
    """Mean over t[0]..t[-1] of samples f (first axis time), trapezoidal rule."""
    dt = np.diff(t)
    return np.tensordot(dt, 0.5 * (f[1:] + f[:-1]), axes=(0, 0)) / (t[-1] - t[0])


def least_power(body, forcings, speed):
    """Least power (W) with which a travelling sine can drive Taylor's swimmer at ``speed`` (m/s).

    Taylor's least-work curve (Fig. 2, dashed) at K = C_N^2 R_V, R_V = 2 a rho_f V / mu, times
    rho_f a C_N V^3 per unit length, times the body length; a is the length-mean drag radius:
    :meth:`anguilla.fluids.forcing.TaylorDragForcing.least_power`. ``forcings``: a run's
    (``result.forcings``), or one forcing. NaN if none of them is Taylor's drag or the speed is not
    positive.
    """
    return forcing.least_power(body, forcings, speed)


def analyse(result, periods=1):
    """Energetics of ``result`` (a :class:`anguilla.simulator.simulation.SimulationResult`) over its last
    ``periods`` whole activation periods; see the module docstring."""
    if not hasattr(result, "parameters") or not hasattr(result, "last_periods"):
        raise ValueError(f"result = {result!r} must be an anguilla.SimulationResult (a run of anguilla.simulate)")
    params = result.parameters
    if params.get("softening"):
        raise ValueError("energetics with softening = True are not available: the softened "
                         "stiffness changes in time, which the energy balance here does not include")
    if params.get("ends", "free") != "free":
        raise ValueError(f"energetics need free ends (ends = {params.get('ends')!r} given)")
    sl = result.last_periods(periods)
    periods = (sl.stop - sl.start - 1) // result.samples_per_period
    body = result.body
    h = body.h
    t = result.t[sl]
    phi, phid = result.phi[sl], result.phid[sl]
    x, y = mechanics.positions(h, result.x1[sl], result.y1[sl], phi)
    vx, vy = mechanics.velocities(h, result.vx1[sl], result.vy1[sl], phi, phid)
    M = body.total_mass
    X = np.stack([x @ body.mass, y @ body.mass], -1) / M
    duration = t[-1] - t[0]
    U = float(np.linalg.norm(X[-1] - X[0]) / duration)
    # a swimmer that does not move (no fluid, or holding station) has no cost of transport: NaN,
    # said, rather than an energy divided by a round-off displacement (1e8 J/(kg m) without fluid)
    moving = np.linalg.norm(X[-1] - X[0]) > kinematics.STATION_HOLDING * body.length
    if not moving:
        warnings.warn(f"the body moves {np.linalg.norm(X[-1] - X[0]):.2g} m over the window (less than "
                      f"{kinematics.STATION_HOLDING:g} of its length): the cost of transport is NaN",
                      kinematics.KinematicsWarning, stacklevel=3)
    # the fluid's terms, summed over the run's forcings (anguilla.fluids.forcing: each says what it
    # does to the body directly, what it stores in the fluid and what it sheds into a wake)
    p_fluid, fluid_kinetic, p_wake = np.zeros(len(t)), np.zeros(len(t)), np.zeros(len(t))
    for f in result.forcings:
        p_fluid = p_fluid + f.power(body, t, x, y, vx, vy, phi, phid)
        fluid_kinetic = fluid_kinetic + f.fluid_kinetic_energy(body, phi, phid, vx, vy)
        p_wake = p_wake + f.wake_power(body, phi, phid, vx, vy)
    kinetic = 0.5 * np.sum(body.inertia * phid**2 + body.mass * (vx**2 + vy**2), axis=-1)
    dT = float(fluid_kinetic[-1] - fluid_kinetic[0])
    power_to_fluid = -float(_trapezoid_mean(t, p_fluid)) + dT / duration - float(_trapezoid_mean(t, p_wake))
    least = least_power(body, result.forcings, U)
    if params.get("prescribed_shape") is not None:
        dK = float(kinetic[-1] - kinetic[0])
        active = power_to_fluid + dK / duration
        nan = float("nan")
        # no balance is checked here (the mechanism's power is defined by it): residual NaN
        return Energetics(periods, (float(t[0]), float(t[-1])), U, power_to_fluid, active, nan, nan,
                          nan, dK, 0.0, nan, least, active / (M * U) if moving else float("nan"),
                          least / power_to_fluid if power_to_fluid > 0 else nan,
                          least / active if active > 0 else nan)
    # the preferred curvature the run used (from its samples when the actuation read the body)
    kappa, kappa_t = result.preferred_curvature(sl)
    # the muscles' power: the active moment EI kappa_pref times the bending rate (force times
    # shortening velocity, both sides of each joint), whose positive and negative parts are what
    # muscle physiologists count (issue 22)
    muscle_power = h * body.EI * kappa * np.diff(phid, axis=-1) / h   # (n_t, N - 1)
    if getattr(result.actuation, "moment_drive", False):
        # muscles on the rod (anguilla.drives.muscles): the balance counted with the body's own
        # elastic energy 1/2 EI kappa^2
        strain = np.diff(phi, axis=-1) / h
        joint_power = muscle_power
    else:
        # a preferred curvature: the balance counted with the power of the mechanism that moves the
        # rest curvature and the elastic energy 1/2 EI (kappa - kappa_pref)^2. Same mean over whole
        # periods of steady swimming as the muscles' power, but far better conditioned: the muscles'
        # power swings +-1.3 J per period for a net 20 mJ at the base case (most of it bending the
        # body's elasticity and getting it back), so its mean carries the time integration's error
        # magnified some 65 times (1e-3 at the default tolerance, 1e-5 at tolerance 1e-5), this one not
        strain = np.diff(phi, axis=-1) / h - kappa
        joint_power = -h * body.EI * strain * kappa_t            # (n_t, N - 1)
    p_active = joint_power.sum(axis=-1)
    damping = np.sum(body.delta * np.diff(phid, axis=-1) ** 2 / h, axis=-1)
    elastic = 0.5 * np.sum(h * body.EI * strain**2, axis=-1)
    mean_active = float(_trapezoid_mean(t, p_active))
    dH = (kinetic[-1] + elastic[-1]) - (kinetic[0] + elastic[0]) + dT
    rate = _trapezoid_mean(t, p_fluid - damping + p_active + p_wake) * duration
    residual = float((dH - rate) / (mean_active * duration)) if mean_active != 0 else float("nan")
    per_period = duration / periods
    return Energetics(
        periods=periods, window=(float(t[0]), float(t[-1])), swimming_speed=U,
        power_to_fluid=power_to_fluid, active_power=mean_active,
        positive_work=float(np.sum(_trapezoid_mean(t, np.maximum(muscle_power, 0.0)))) * per_period,
        negative_work=float(np.sum(_trapezoid_mean(t, np.minimum(muscle_power, 0.0)))) * per_period,
        damping_power=float(_trapezoid_mean(t, damping)),
        kinetic_energy_change=float(kinetic[-1] - kinetic[0]),
        elastic_energy_change=float(elastic[-1] - elastic[0]), balance_residual=residual,
        least_power=least, cost_of_transport=mean_active / (M * U) if moving else float("nan"),
        efficiency=least / power_to_fluid if power_to_fluid > 0 else float("nan"),
        efficiency_active=least / mean_active if mean_active > 0 else float("nan"),
        fluid_kinetic_energy_change=dT, wake_power=-float(_trapezoid_mean(t, p_wake)))
