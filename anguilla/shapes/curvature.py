"""Preferred curvature kappa(s, t): the activation of the rod (Sects. 3.3, 4; docs/readings.md#preferred-curvature).

The standard activation of Sect. 4 is the curvature kappa0 of the *intrinsic sine*: the sine
y0 = B sin(2 pi x / lambda) whose one wavelength has arc length l (lambda from eq. 14), written
as a function of arc length zeta and so periodic in zeta with period l. It travels head -> tail
along the body at u = f l (one body length per period; u = 40 cm/s at f = 2 Hz, l = 20 cm):

    kappa(s, t) = scale(s) * kappa0(s - u t) + mean_curvature.

``scale`` carries the variants of Sect. 4.3.3 (see :func:`sine_activation`). kappa0 is
represented by its Fourier series in zeta, computed once to near machine precision, so that
kappa and its rate d kappa / dt (needed by the energy balance) are exact and cheap to evaluate.

Any callable ``kappa(s, t)`` (s an array of arc lengths in m, t a time in s, returning 1/m)
can be used instead, e.g. the muscle-driven curvature of Sect. 3.2; wrap it in
:class:`CallableCurvature` to give it a rate.
"""
from __future__ import annotations

from typing import Callable, Protocol, Tuple, runtime_checkable

import numpy as np
from scipy import special

from anguilla.shapes import intrinsic
from anguilla.theory import taylor
from anguilla.common import validation
from anguilla.common.choices import SINE_ACTIVATIONS


@runtime_checkable
class Curvature(Protocol):
    """What an activation must implement to drive :func:`anguilla.simulate`.

    An activation is the preferred curvature kappa(s, t) (1/m) of the rod at arc lengths s (m)
    and times t (s). The simulator asks for it at fixed arc lengths (the joints) and many times,
    so the interface separates the two:

    ``prepare(s)``
        Called once with the array of arc lengths; returns ``evaluate``.
    ``evaluate(t)``
        Returns ``(kappa, kappa_t)``: the curvature and its rate d kappa/dt (1/(m s)) at the
        prepared arc lengths, arrays of the shape of s. The rate enters the energy balance
        (anguilla.rod.mechanics) and the time table that the compiled loop interpolates (cubic Hermite in
        time), so it should be exact where it can be.
    ``__call__(s, t)``
        kappa(s, t) directly (plots, intrinsic shapes).

    Optional attributes, used when present: ``frequency`` (Hz; sets the activation period T of
    the MAS and the time step) and ``wave_speed`` (m/s; the u of V/u). Without them
    :func:`anguilla.simulate` uses its ``frequency`` argument and u = f l / wavelengths.

    :class:`SineCurvature` (the paper's activation, which the compiled loop also recognises by type
    and interpolates from its own grid), :class:`CallableCurvature` (any ``kappa(s, t)``, rate by
    central differences) and :class:`anguilla.shapes.calcium.MuscleActivation` (Sect. 3.2) implement it.
    A plain callable given to ``simulate(activation=...)`` is wrapped in CallableCurvature.

    Example: a standing wave of curvature, 2 Hz::

        class Standing:
            frequency = 2.0

            def __call__(self, s, t):
                return 30.0 * np.sin(np.pi * s / 0.2) * np.sin(4 * np.pi * t)

            def prepare(self, s):
                s = np.asarray(s, float)
                shape = 30.0 * np.sin(np.pi * s / 0.2)
                return lambda t: (shape * np.sin(4 * np.pi * t), shape * 4 * np.pi * np.cos(4 * np.pi * t))

        anguilla.simulate(activation=Standing(), t_end=2.0)
    """

    def prepare(self, s) -> Callable[[float], Tuple[np.ndarray, np.ndarray]]:
        ...

    def __call__(self, s, t) -> np.ndarray:
        ...


def _sine_theta_of_arclength(zeta, beta, lam):
    """theta = 2 pi x / lambda at arc length zeta along y = B sin(theta) (Newton, vectorised).

    zeta(theta) = (lambda / 2 pi) sqrt(1 + beta^2) E(theta | m), m = beta^2 / (1 + beta^2).
    """
    m = beta**2 / (1.0 + beta**2)
    scale = lam / (2.0 * np.pi) * np.sqrt(1.0 + beta**2)
    period = 4.0 * scale * special.ellipe(m)  # arc length of one wavelength
    theta = 2.0 * np.pi * zeta / period  # exact for beta = 0
    for _ in range(60):
        f = scale * special.ellipeinc(theta, m) - zeta
        df = lam / (2.0 * np.pi) * np.sqrt(1.0 + (beta * np.cos(theta)) ** 2)
        step = f / df
        theta = theta - step
        if np.max(np.abs(step)) < 1e-15 * max(1.0, np.max(np.abs(theta))):
            break
    return theta


class SineCurvature:
    """kappa(s, t) = scale(s) kappa0(s - u t) + mean, kappa0 the curvature of the intrinsic sine.

    Parameters
    ----------
    amplitude : float
        B, m: the amplitude of the intrinsic sine, 0 <= B < l_w / 4.
    length : float
        l, m: the body length.
    wavelengths : float
        Number of wavelengths w per body length (default 1): the intrinsic sine has arc length
        l_w = l / w per wavelength.
    frequency : float
        f, Hz (default 2): the wave speed along the body is u = f l_w.
    mean_curvature : float
        kappa_bar, 1/m, added everywhere (turning, Fig. 9).
    scale : array_like or callable, optional
        Factor multiplying kappa0 as a function of s (default 1).
    """

    def __init__(self, amplitude, length, wavelengths=1.0, frequency=2.0, mean_curvature=0.0,
                 scale=None):
        self.length = validation.real("length", length, 0.0, low_open=True)
        self.wavelengths = validation.real("wavelengths", wavelengths, 0.0, 1000.0, low_open=True)
        lw = self.length / self.wavelengths
        try:
            self.amplitude = validation.real("amplitude", amplitude, 0.0, lw / 4.0, high_open=True)
        except ValueError as error:
            # say where the limit comes from: a sine of arc length l_w per wave has B < l_w / 4
            raise ValueError(f"{error} (m): B < l / (4 wavelengths) = {lw / 4.0:.4g} m for l = "
                             f"{self.length:g} m and wavelengths = {self.wavelengths:g}") from None
        self.frequency = validation.real("frequency", frequency, 0.0, low_open=True)
        self.mean_curvature = validation.real("mean_curvature", mean_curvature)
        self.period_length = lw
        self.wave_speed = self.frequency * lw  #: u, m/s
        self._scale = scale
        self.b_over_lambda = float(taylor.b_over_lambda_from_amplitude(self.amplitude, lw))
        self.wavelength = lw / float(taylor.arclength_ratio(self.b_over_lambda))
        self._coeffs = self._fourier()

    # kappa0 as a Fourier series in zeta ------------------------------------------------------
    def _fourier(self):
        beta = 2.0 * np.pi * self.b_over_lambda
        lam = self.wavelength
        for n in (64, 128, 256, 512, 1024, 2048, 4096):
            zeta = np.arange(n) * self.period_length / n
            theta = _sine_theta_of_arclength(zeta, beta, lam)
            kappa = (-(2.0 * np.pi / lam) * beta * np.sin(theta)
                     / (1.0 + (beta * np.cos(theta)) ** 2) ** 1.5)
            c = np.fft.rfft(kappa) / n
            peak = np.max(np.abs(c)) if np.any(c) else 1.0
            if np.all(np.abs(c[-max(4, n // 16):]) < 1e-13 * peak) or n == 4096:
                c[1:] *= 2.0
                keep = np.flatnonzero(np.abs(c) > 1e-15 * peak)
                kmax = int(keep.max()) + 1 if keep.size else 1
                return c[:kmax]
        raise AssertionError("unreachable")  # pragma: no cover

    def intrinsic(self, zeta):
        """kappa0(zeta), 1/m, the curvature of the intrinsic sine at arc length zeta (m)."""
        k = np.arange(self._coeffs.size)
        phase = np.exp(2j * np.pi * np.multiply.outer(np.asarray(zeta, float), k) / self.period_length)
        return np.real(phase @ self._coeffs)

    def grid(self, points=4096):
        """kappa0 and d kappa0 / d zeta on a uniform grid of one period (from the Fourier series)."""
        if getattr(self, "_grid", None) is None:
            zeta = np.arange(points) * self.period_length / points
            k = np.arange(self._coeffs.size)
            omega = 2.0 * np.pi / self.period_length
            phase = np.exp(1j * omega * np.multiply.outer(zeta, k))
            self._grid = (np.real(phase @ self._coeffs), np.real(phase @ (1j * omega * k * self._coeffs)))
        return self._grid

    def scale(self, s):
        if self._scale is None:
            return np.ones_like(np.asarray(s, float))
        return np.broadcast_to(self._scale(s) if callable(self._scale) else self._scale,
                               np.shape(s)).astype(float)

    def prepare(self, s):
        """Precompute for fixed arc lengths s: returns an evaluator (kappa, kappa_t) of t."""
        s = np.asarray(s, float)
        k = np.arange(self._coeffs.size)
        omega = 2.0 * np.pi / self.period_length
        base = self.scale(s)[:, None] * np.exp(1j * omega * np.multiply.outer(s, k)) * self._coeffs
        rate_factor = -1j * omega * k * self.wave_speed
        mean = self.mean_curvature

        def evaluate(t):
            e = np.exp(-1j * omega * k * self.wave_speed * t)
            kappa = np.real(base @ e) + mean
            kappa_t = np.real(base @ (rate_factor * e))
            return kappa, kappa_t

        return evaluate

    def __call__(self, s, t):
        """kappa(s, t), 1/m."""
        return self.prepare(s)(t)[0]

    def rate(self, s, t):
        """d kappa / dt (s, t), 1/(m s)."""
        return self.prepare(s)(t)[1]


class CallableCurvature:
    """A user's kappa(s, t) (1/m), with its rate by a central difference unless ``rate`` is given.

    Parameters
    ----------
    func : callable
        ``func(s, t)`` with s an array (m) and t a float (s), returning an array like s.
    rate : callable, optional
        ``rate(s, t)``, d kappa/dt in 1/(m s).
    dt : float
        Step of the central difference for the rate (s), default 1e-5.
    """

    def __init__(self, func, rate=None, dt=1e-5):
        if not callable(func):
            raise ValueError(f"activation = {func!r} must be callable as kappa(s, t)")
        self.func = func
        self._rate = rate
        self.dt = validation.real("dt", dt, 0.0, low_open=True)
        self.wave_speed = getattr(func, "wave_speed", None)
        self.frequency = getattr(func, "frequency", None)

    def prepare(self, s):
        s = np.asarray(s, float)

        def evaluate(t):
            try:
                kappa = np.asarray(self.func(s, t), float)
            except TypeError as error:
                # a function of the wrong signature failed inside the user's own code
                raise ValueError(f"activation = {self.func!r} must be callable as kappa(s, t) with s an array (m) "
                                 f"and t a float (s): calling it failed with TypeError: {error}") from None
            except ValueError as error:
                raise ValueError(f"activation kappa(s, t) at t = {t!r} did not return numbers: {error}") from None
            if kappa.shape != s.shape or not np.all(np.isfinite(kappa)):
                raise ValueError(f"activation kappa(s, t) at t = {t!r} returned "
                                 f"{'non-finite values' if kappa.shape == s.shape else f'shape {kappa.shape}'}"
                                 f"; it must return finite values of shape {s.shape}")
            if self._rate is not None:
                kt = np.asarray(self._rate(s, t), float)
            else:
                kt = (np.asarray(self.func(s, t + self.dt), float)
                      - np.asarray(self.func(s, t - self.dt), float)) / (2 * self.dt)
            return kappa, kt

        return evaluate

    def __call__(self, s, t):
        return self.prepare(s)(t)[0]

    def rate(self, s, t):
        return self.prepare(s)(t)[1]


def sine_activation(amplitude, body, *, variant="constant-curvature", wavelengths=1.0,
                    frequency=2.0, mean_curvature=0.0, reference_modulus=0.7e6, envelope=None):
    """The preferred curvature of Sect. 4 for a given body, with the paper's variants.

    Parameters
    ----------
    amplitude : float
        B, m, of the intrinsic sine (for ``"constant-activation"`` with varying E: the
        amplitude at ``reference_modulus``, see below).
    body : anguilla.rod.body.Body
    variant : {"constant-curvature", "constant-activation"}
        ``"constant-curvature"``: kappa = kappa0 along the body and for every E.
        ``"constant-activation"``: the activation (kappa_sin of eq. 49) is fixed, so that
        kappa = kappa0 * (b0 / b(s)) * (E_ref / E): it grows toward a tapered tail
        (Sect. 4.3.3) and falls as E grows (Fig. 13 left, B given at E_ref = 0.7 MPa).
    wavelengths, frequency, mean_curvature
        As in :class:`SineCurvature`.
    reference_modulus : float
        E_ref, Pa (default 0.7e6).
    envelope : callable, optional
        g(s), s in m: a dimensionless factor multiplying the preferred curvature along the body
        (beyond the paper; e.g. :func:`exponential_envelope`). B is then the amplitude of the
        sine *before* the envelope.
    """
    validation.choice("activation", variant, SINE_ACTIVATIONS)
    if envelope is not None and not callable(envelope):
        raise ValueError(f"envelope = {envelope!r} must be a callable g(s) of arc length s (m), or None")
    E_ref = validation.real("reference_modulus", reference_modulus, 0.0, low_open=True)
    scale = None
    if variant == "constant-activation":
        # b0 = b(0) from the linear taper through the midpoints
        s_m = body.s_nodes
        slope = (body.b_nodes[-1] - body.b_nodes[0]) / (s_m[-1] - s_m[0])
        b0 = float(body.b_nodes[0] - slope * s_m[0])
        if not np.allclose(body.b_nodes, b0 + slope * s_m, rtol=1e-9, atol=0.0):
            # the scale below is the paper's for its linear taper (Sect. 4.3.3); a tabulated
            # profile (anguilla.rod.body.profile_body) is not one
            raise ValueError(f"activation = 'constant-activation' is defined for the paper's linearly tapered rod; "
                             f"body {getattr(body, 'name', 'rod')!r} has another width profile: use "
                             "'constant-curvature' or an activation of your own")
        factor = E_ref / body.youngs_modulus

        def activation_scale(s, b0=b0, slope=slope, factor=factor):
            return factor * b0 / (b0 + slope * np.asarray(s, float))

        scale = activation_scale
    if envelope is not None:
        # checked once here, so that a bad envelope fails naming itself, not deep in the kernel
        validation.real_array("envelope(s)", np.broadcast_to(envelope(body.s_joints), body.s_joints.shape))
        inner = scale

        def with_envelope(s, inner=inner, envelope=envelope):
            base = 1.0 if inner is None else inner(s)
            return base * np.asarray(envelope(np.asarray(s, float)), float)

        scale = with_envelope

    return SineCurvature(amplitude, body.length, wavelengths=wavelengths, frequency=frequency,
                         mean_curvature=mean_curvature, scale=scale)


def exponential_envelope(growth, length):
    """g(s) = exp(growth (s/l - 1)): 1 at the tail, exp(-growth) at the head (dimensionless).

    The form fitted to the lateral amplitude of swimming eels, A(s) = A_tail exp(alpha (s/l - 1))
    (e.g. Tytell & Lauder 2004, J. Exp. Biol. 207, 1825-1841, for the American eel). ``growth``
    is alpha (>= 0 grows toward the tail), ``length`` l in m.
    """
    alpha = validation.real("growth", growth, -50.0, 50.0)
    length = validation.real("length", length, 0.0, low_open=True)

    def envelope(s):
        return np.exp(alpha * (np.asarray(s, float) / length - 1.0))

    envelope.growth, envelope.length = alpha, length
    return envelope


class MidlineCurvature:
    """The preferred curvature whose intrinsic shape is a given travelling midline (beyond the paper).

    The midline is y(x, t) = A(x) sin(2 pi (x / lambda - f t)), x along the body axis from the
    head, A(x) = ``amplitude`` * ``envelope(x)``: the form in which swimming kinematics are
    reported (lateral amplitude envelope, body wavelength, tail-beat frequency). At each time the
    curve is measured by arc length s from the head, and kappa(s, t) is its curvature
    y_xx / (1 + y_x^2)^(3/2) there -- so that a rod following its preferred curvature exactly has
    that midline, up to a rigid motion. In time, kappa is represented by its Fourier series
    (it is periodic with period 1/f), which also gives kappa_t.

    Parameters
    ----------
    amplitude : float
        A where the envelope is 1, m, > 0. The curve is longer than its x-extent, so the tail
        (arc length l) lies at some x_tail < l: with an envelope that is 1 at x = l (as
        :func:`exponential_envelope`), the tail's amplitude is ``amplitude * envelope(x_tail)``,
        somewhat less than ``amplitude`` (0.89 of it for A = 2 cm, lambda = 12 cm, growth 2).
    wavelength : float
        lambda of the body wave along x, m, > 0.
    length : float
        l, the body's arc length, m.
    frequency : float
        f, Hz (default 2). The wave speed along x is f lambda (``wave_speed``, m/s; the MAS is
        taken against it).
    envelope : callable, optional
        Dimensionless factor of x (m), default 1; e.g. :func:`exponential_envelope`.
    points : int
        Grid of x for the arc length and curvature (default 4001).
    """

    def __init__(self, amplitude, wavelength, length, frequency=2.0, envelope=None, points=4001):
        self.amplitude = validation.real("amplitude", amplitude, 0.0, low_open=True)
        self.wavelength = validation.real("wavelength", wavelength, 0.0, low_open=True)
        self.length = validation.real("length", length, 0.0, low_open=True)
        self.frequency = validation.real("frequency", frequency, 0.0, low_open=True)
        self.wave_speed = self.frequency * self.wavelength
        self.points = validation.integer("points", points, 101, 10**6)
        if envelope is not None and not callable(envelope):
            raise ValueError(f"envelope = {envelope!r} must be a callable of x (m), or None")
        self._x = np.linspace(0.0, self.length, self.points)  # s(l) >= l: the body lies within
        g = np.ones_like(self._x) if envelope is None else np.broadcast_to(
            validation.real_array("envelope(x)", envelope(self._x)), self._x.shape).astype(float)
        A = self.amplitude * g
        dx = self._x[1] - self._x[0]
        self._A, self._A1 = A, np.gradient(A, dx, edge_order=2)
        self._A2 = np.gradient(self._A1, dx, edge_order=2)

    def midline(self, x, t):
        """y(x, t), m."""
        A = np.interp(x, self._x, self._A)
        return A * np.sin(2 * np.pi * (np.asarray(x, float) / self.wavelength - self.frequency * t))

    def _kappa(self, s, t):
        k = 2 * np.pi / self.wavelength
        theta = k * self._x - 2 * np.pi * self.frequency * t
        sn, cs = np.sin(theta), np.cos(theta)
        y1 = self._A1 * sn + self._A * k * cs
        y2 = self._A2 * sn + 2 * self._A1 * k * cs - self._A * k**2 * sn
        ds = np.sqrt(1.0 + y1**2)
        arc = np.concatenate([[0.0], np.cumsum(0.5 * (ds[1:] + ds[:-1]) * np.diff(self._x))])
        return np.interp(s, arc, y2 / ds**3)

    def prepare(self, s, samples=128):
        """Evaluator (kappa, kappa_t) of t at the arc lengths s (m).

        kappa is periodic in t with period 1/f: it is sampled ``samples`` times per period and
        evaluated, with its rate, from that Fourier series in time (spectrally accurate, and
        fast enough for the simulator's time table).
        """
        s = validation.real_array("s", s, 0.0, self.length)
        times = np.arange(samples) / (samples * self.frequency)
        coeffs = np.fft.rfft(np.array([self._kappa(s, t) for t in times]), axis=0) / samples
        coeffs[1:] *= 2.0
        if samples % 2 == 0:
            coeffs[-1] /= 2.0                      # the Nyquist term is not doubled
        omega = 2 * np.pi * self.frequency * np.arange(coeffs.shape[0])

        def evaluate(t):
            e = np.exp(1j * omega * t)
            return np.real(e @ coeffs), np.real((1j * omega * e) @ coeffs)

        return evaluate

    def __call__(self, s, t):
        """kappa(s, t), 1/m."""
        return self._kappa(np.asarray(s, float), t)


def intrinsic_amplitude(curvature, length, t=0.0, points=4001):
    """Lateral half-amplitude (m) of the intrinsic shape of kappa(., t) along a body of ``length``.

    The shape of :func:`anguilla.shapes.intrinsic.shape_from_curvature` with the tangent angle made
    zero-mean (the shape's mean direction along x), which also serves tapered rods, whose
    curvature is not periodic along the body. For a periodic curvature the chord alignment of
    Figs. 6-7 is exact instead (it differs by ~3e-4 relative for the B = 2.5 cm sine).
    """
    return intrinsic.shape_from_curvature(lambda s: np.asarray(curvature(s, t), float), length,
                                          points=points, align="mean").amplitude
