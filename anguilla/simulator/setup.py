"""The set-up of a run: every argument of :func:`anguilla.simulate` checked once, and routed.

:func:`set_up` builds the body, the actuation (anguilla.drives.actuation) and the forcings
(anguilla.fluids.forcing) from simulate's keywords, refuses bad or conflicting input before any work
(naming the parameter, its value and the allowed range), and picks the runner of
:mod:`anguilla.simulator.routes` that will integrate it.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from anguilla.shapes import curvature as act
from anguilla.drives import actuation as actuation_models
from anguilla.rod import body as bodymod
from anguilla.fluids import resistive as fluid_models
from anguilla.fluids import forcing as forcing_models
from anguilla.shapes import calcium
from anguilla.fluids import reactive
from anguilla.rod import mechanics
from anguilla.common import validation
from anguilla.simulator.result import (AccuracyWarning, DiscretisationWarning, SimulationError, SimulationResult)
from anguilla.common.choices import ENDS, HYDRODYNAMICS, METHODS, SCIPY_METHODS  # noqa: F401
from anguilla.simulator.routes import DEFAULT_RTOL, DEFAULT_TOLERANCE, MAX_TOLERANCE, MIN_TOLERANCE, SCHEMES
from anguilla.shapes import profiles



PRESCRIBED_DT = 5.0e-4  #: s, RK4 step of the prescribed-shape path (Sect. 4.1)

MAX_SAMPLE_BYTES = 4 * 2**30  #: largest memory for the samples of a run (simulate refuses more)

#: largest turn (rad) of the preferred curvature between neighbouring links, max |kappa| h,
#: before simulate warns: beyond it the chords of the links depart from the arc by more than
#: (kappa h)^2 / 24 ~ 4 % and the discrete rod crumples (a run at 2.7 rad per link gave a
#: thousand times the base case's active power and a body wavelength of the wrong sign)
MAX_TURN_PER_LINK = 1.0

#: the turn per link (rad) past which simulate refuses to run (SimulationError) unless
#: allow_unreliable=True: the measured run at 2.7 rad per link had crumpled
CRUMPLE_TURN_PER_LINK = 2.7

def taylor_drag_law(body, fluid_density=1.0e3, viscosity=1.0e-3, normal_coefficient=1.0):
    """Taylor's drag (9)-(11) at the link midpoints as a body-force law (x, y, vx, vy, phi, t).

    A :class:`anguilla.fluids.resistive.TaylorDrag` (see :mod:`anguilla.fluids.resistive` for the interface of force
    laws): the compiled kernel recognises it by its type.
    """
    return fluid_models.TaylorDrag.for_body(body, fluid_density, viscosity, normal_coefficient)

def _check_resolution(body, curvature, frequency, allow_unreliable=False):
    """Warn (DiscretisationWarning) if the preferred curvature turns too far between links; refuse
    (SimulationError) past the turn where the discrete rod crumples, unless ``allow_unreliable``."""
    evaluate = curvature.prepare(body.s_joints)
    turn = body.h * max(float(np.max(np.abs(evaluate(t)[0]))) for t in np.linspace(0.0, 1.0 / frequency, 17))
    if turn > MAX_TURN_PER_LINK:
        wanted = int(np.ceil(body.n_links * turn / (0.5 * MAX_TURN_PER_LINK)))
        remedy = (f"use n_links >= {wanted} (a turn of {0.5 * MAX_TURN_PER_LINK:g} rad per link) or a smaller "
                  "amplitude, mean curvature or envelope")
        if turn > CRUMPLE_TURN_PER_LINK and not allow_unreliable:
            raise SimulationError(
                f"the preferred curvature turns by up to {turn:.2f} rad ({np.degrees(turn):.0f} deg) between "
                f"neighbouring links (n_links = {body.n_links}): past {CRUMPLE_TURN_PER_LINK:g} rad per link the "
                f"discrete rod crumples and its results mean nothing; {remedy} (allow_unreliable=True runs "
                "it anyway); nothing was run", None)
        warnings.warn(f"the preferred curvature turns by up to {turn:.2f} rad ({np.degrees(turn):.0f} deg) "
                      f"between neighbouring links (n_links = {body.n_links}): the links' chords depart from "
                      f"the curve by about {100 * turn**2 / 24:.0f} %, so the results are those of a coarse "
                      f"discrete rod, not of the continuum (past {CRUMPLE_TURN_PER_LINK:g} rad per link the rod "
                      f"crumples); {remedy}",
                      DiscretisationWarning, stacklevel=4)

#: the most fixed steps a run may ask for (1e8: about 20 minutes at N = 40 on one core)
MAX_FIXED_STEPS = 1.0e8


def _provenance(value):
    """An argument as plain JSON-able data for ``result.parameters`` (callables by name)."""
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, dict):
        return {k: _provenance(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_provenance(v) for v in value]
    return f"<{type(value).__name__}>"

def _check_force_law(law, body, q0, v0):
    """A user's force law is called once at the initial state: it must return two finite arrays of one
    value per link (a law returning 'a' failed inside the unpacking, one returning NaN was reported as
    a too-large time step)."""
    phi, phid = q0[2:], v0[2:]
    try:
        out = mechanics.body_forces(body, phi, phid, v0[0], v0[1], law, 0.0)[2:]
        # one number per link, or one for all (broadcast, as the integrators use it)
        wx, wy = (np.broadcast_to(np.asarray(w, float), (body.n_links,)) for w in out)
    except (TypeError, ValueError) as error:
        raise ValueError(f"fluid = {law!r}: a force law must return (Wx, Wy), two arrays of {body.n_links} "
                         f"numbers (N/m, one per link); at the initial state it failed with {type(error).__name__}: "
                         f"{error}") from None
    if wx.shape != (body.n_links,) or wy.shape != (body.n_links,) or not (np.all(np.isfinite(wx))
                                                                         and np.all(np.isfinite(wy))):
        raise ValueError(f"fluid = {law!r}: a force law must return (Wx, Wy), two arrays of {body.n_links} finite "
                         f"numbers (N/m, one per link); at the initial state it returned shapes {wx.shape} and "
                         f"{wy.shape}" + (" with non-finite values" if wx.shape == wy.shape == (body.n_links,) else ""))


def _initial_state(body, curvature, initial_state):
    n = body.n_links
    if initial_state is None:
        # at rest in the discrete intrinsic shape, phi_{i+1} - phi_i = h kappa_i(0), mean angle 0
        kappa0 = curvature.prepare(body.s_joints)(0.0)[0]
        phi = np.concatenate([[0.0], np.cumsum(body.h * kappa0)])
        phi -= np.average(phi, weights=body.mass)
        x, y = mechanics.positions(body.h, 0.0, 0.0, phi)
        m = body.mass
        x1, y1 = -(x @ m) / m.sum(), -(y @ m) / m.sum()  # mass centre at the origin
        return np.concatenate([[x1, y1], phi]), np.zeros(n + 2)
    if not isinstance(initial_state, dict) or "q" not in initial_state or \
            not set(initial_state) <= {"q", "v"}:
        raise ValueError(f"initial_state = {initial_state!r} must be a dict {{'q': ..., 'v': ...}} "
                         f"of arrays of shape ({n + 2},) = (x1, y1, phi_1..phi_N) and their rates "
                         "('v' optional, default at rest)")
    try:
        q = np.asarray(initial_state["q"], float)
        v = np.asarray(initial_state.get("v", np.zeros(n + 2)), float)
    except (TypeError, ValueError):
        raise ValueError(f"initial_state['q'] and ['v'] must be arrays of numbers of shape ({n + 2},)") from None
    if q.shape != (n + 2,) or v.shape != (n + 2,) or not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
        raise ValueError(f"initial_state must hold finite 'q' and 'v' of shape ({n + 2},) "
                         "= (x1, y1, phi_1..phi_N) and their rates")
    return q, v

@dataclass(frozen=True)
class SetUp:
    """A validated run: everything ``simulate`` checked once, for the route that runs it.

    ``route`` picks the runner from :data:`_ROUTES` ("sbdf2", "python", "scipy", "periodic",
    "prescribed"); ``scheme`` the SBDF2 variant ("tolerance", "extrapolated", "fixed", "adaptive").
    """

    route: str
    scheme: str
    body: bodymod.Body
    curvature: object
    law: object
    wave_speed: float
    frequency: float
    wavelengths: float
    t_end: float
    output_interval: float
    dt: float
    tol: float
    max_step: float
    coarse_step: float
    tolerance: float
    until_converged: bool
    mas_tolerance: float
    method: str
    rtol: float
    atol: float
    soft: np.ndarray
    q0: np.ndarray
    v0: np.ndarray
    params: dict
    profile: object = None  #: the prescribed shape (route "prescribed")
    reactive: object = None  #: the reactive link model (anguilla.fluids.reactive.LinkModel), or None
    allow_unreliable: bool = False  #: warn instead of refusing a run past the accuracy contract
    com_velocity: tuple = (0.0, 0.0)  #: its starting velocity, m/s
    actuation: object = None  #: what sets the preferred curvature (anguilla.drives.actuation)
    forcings: tuple = ()  #: the compiled forcings, summed (anguilla.fluids.forcing)

    @property
    def period(self):
        return 1.0 / self.frequency

    def result(self, t, q, v, state=None, complete=True, wave_speed=None):
        return SimulationResult(t, q[:, 0], q[:, 1], q[:, 2:], v[:, 0], v[:, 1], v[:, 2:],
                                self.body, self.curvature, self.law, self.period,
                                self.wave_speed if wave_speed is None else wave_speed,
                                self.params, complete, reactive=self.reactive,
                                actuation=self.actuation,
                                actuation_state=np.zeros((len(t), 0)) if state is None else state)

#: simulate's arguments that describe the rod; a ``body=`` given to simulate replaces them
BODY_GEOMETRY = ("length", "radius", "height", "n_links", "density", "youngs_modulus", "damping_coefficient",
                 "damping", "taper", "circular")


def check_body_arguments(body, given, defaults):
    """Refuse geometry arguments given beside ``body`` (they would be ignored), naming them.

    ``given``: simulate's arguments; ``defaults``: its signature's defaults. A value equal to the
    body's own (its length, number of links, density or Young's modulus) is not a conflict.
    """
    own = {"length": body.length, "n_links": body.n_links, "density": body.density,
           "youngs_modulus": body.youngs_modulus}

    def same(value, reference):
        try:
            return value is reference or bool(np.all(value == reference)) and np.shape(value) == np.shape(reference)
        except (TypeError, ValueError):
            return False

    ignored = [f"{name} = {given[name]!r}" for name in BODY_GEOMETRY
               if not same(given[name], defaults[name]) and not (name in own and same(given[name], own[name]))]
    if ignored:
        raise ValueError(f"{', '.join(ignored)} would be ignored with body = {body.name!r}, which brings its own "
                         "geometry and material: set them when building the body")


def set_up(*, amplitude, length, radius, height, n_links, density, youngs_modulus,
            damping_coefficient, damping, taper, circular, activation, mean_curvature, wavelengths,
            frequency, reference_modulus, softening, fluid, fluid_density, viscosity,
            normal_coefficient, t_end, dt, output_interval, until_converged, mas_tolerance, method,
            rtol, atol, max_step, coarse_step, initial_state, prescribed_shape, ends, muscle_arm,
            envelope, hydrodynamics, added_mass_coefficient, allow_unreliable, tolerance=None, scheme=None,
            body=None):
    """Check every argument of :func:`simulate` once, before any work; return a :class:`SetUp`."""
    arguments = dict(locals())
    if body is None:
        body = bodymod.make_body(length=length, n_links=n_links, radius=radius, height=height,
                                 taper=taper, circular=circular, density=density,
                                 youngs_modulus=youngs_modulus,
                                 damping_coefficient=damping_coefficient, damping=damping)
    else:
        if not isinstance(body, bodymod.Body):
            raise ValueError(f"body = {body!r} must be an anguilla.rod.body.Body (e.g. anguilla.rod.body.named_body"
                             "('american-eel')), or None for the rod the geometry arguments describe")
        # simulate() has refused geometry arguments that the body would make it ignore
        # (check_body_arguments); they are left out of the provenance, which records the body
        for name in BODY_GEOMETRY:
            arguments.pop(name, None)
        length = body.length
        # provenance: the body by name and source, not as '<Body>'
        arguments["body"] = {"name": body.name, "n_links": body.n_links, "length": body.length, "source": body.source}
    validation.boolean("softening", softening)
    # arguments that mean something only with another one are refused where they would be ignored
    # (each ran silently: issue 24's demanding-user rerun)
    if damping is not None and validation.real("damping_coefficient", damping_coefficient, 0.0) != \
            bodymod.DEFAULT_DAMPING_COEFFICIENT:
        raise ValueError(f"damping_coefficient = {damping_coefficient!r} would be ignored with damping = {damping!r}, "
                         "which sets delta itself: give one of them")
    if (activation != "constant-activation" and prescribed_shape is None
            and validation.real("reference_modulus", reference_modulus, 0.0, low_open=True) != 0.7e6):
        raise ValueError(f"reference_modulus = {reference_modulus!r} applies to activation = 'constant-activation' "
                         "(the stiffness its activation is scaled from); it would be ignored with "
                         f"activation = {activation if isinstance(activation, str) else type(activation).__name__!r}")
    if not softening and validation.real("muscle_arm", muscle_arm, 0.0, 1.0, low_open=True) != 1.0:
        raise ValueError(f"muscle_arm = {muscle_arm!r} applies to softening = True (the muscles' arm in the "
                         "softening term (59)); it would be ignored without it")
    if not validation.boolean("until_converged", until_converged) and \
            validation.real("mas_tolerance", mas_tolerance, 0.0, 1.0, low_open=True) != 1.0e-4:
        raise ValueError(f"mas_tolerance = {mas_tolerance!r} applies to until_converged = True (when to stop); "
                         "it would be ignored without it")
    for name, value, default, low in (("viscosity", viscosity, 1.0e-3, 0.0), ("fluid_density", fluid_density, 1.0e3, 0.0),
                                      ("normal_coefficient", normal_coefficient, 1.0, 0.0)):
        value = validation.real(name, value, low, low_open=True)
        if (fluid is False or fluid is None) and value != default:
            raise ValueError(f"{name} = {value!r} would be ignored with fluid = {fluid!r} (no fluid): it applies "
                             "to Taylor's drag and the reactive forces")
    allow_unreliable = validation.boolean("allow_unreliable", allow_unreliable)
    muscle_arm = validation.real("muscle_arm", muscle_arm, 0.0, 1.0, low_open=True)
    mean_curvature = validation.real("mean_curvature", mean_curvature)
    # checked here, before the activation uses them (a callable activation with wavelengths = 0 raised
    # ZeroDivisionError, with frequency = 'abc' numpy's conversion error)
    wavelengths = validation.real("wavelengths", wavelengths, 0.0, 1.0e3, low_open=True)
    frequency = validation.real("frequency", frequency, 0.0, low_open=True)
    if envelope is not None and (callable(activation) or prescribed_shape is not None
                                 or isinstance(activation, actuation_models.Actuation)):
        raise ValueError("envelope applies to the sine activations ('constant-curvature', "
                         "'constant-activation'); give your own activation its envelope instead")
    given_actuation = None
    if isinstance(activation, actuation_models.Actuation):
        # an actuation object (anguilla.drives.actuation): the rod starts in the shape of its curvature
        given_actuation = activation
        curvature = activation.curvature
        wave_speed = getattr(curvature, "wave_speed", None) or float(frequency) * length / float(wavelengths)
    elif callable(activation):
        curvature = activation if isinstance(activation, act.Curvature) else act.CallableCurvature(activation)
        wave_speed = getattr(curvature, "wave_speed", None) or float(frequency) * length / float(wavelengths)
    else:
        curvature = act.sine_activation(amplitude, body, variant=activation, wavelengths=wavelengths,
                                        frequency=frequency, mean_curvature=mean_curvature,
                                        reference_modulus=reference_modulus, envelope=envelope)
        wave_speed = curvature.wave_speed
    if not isinstance(activation, str) and prescribed_shape is None:
        # an activation object brings its own drive: the sine activation's arguments would be ignored
        # (simulate(activation=WilliamsMuscles(...), frequency=3.0) ran at the drive's 2 Hz). Not
        # wavelengths: it still sets the size of the shape in the stepper's error weights
        own = getattr(curvature, "frequency", None)
        meant = [(name, value) for name, value, default in (("amplitude", amplitude, 0.025),
                                                            ("mean_curvature", mean_curvature, 0.0))
                 if validation.real(name, value) != default]
        if own is not None and validation.real("frequency", frequency, 0.0, low_open=True) not in (2.0, float(own)):
            meant.append(("frequency", frequency))
        if meant:
            named = ", ".join(f"{name} = {value!r}" for name, value in meant)
            raise ValueError(f"{named} would be ignored with activation = {type(activation).__name__}(...), which "
                             "sets its own drive: give them to the activation object (or use a sine activation, "
                             "'constant-curvature' or 'constant-activation')")
    frequency = validation.real("frequency", getattr(curvature, "frequency", None) or frequency,
                                0.0, low_open=True)
    if fluid is True:
        law = taylor_drag_law(body, fluid_density, viscosity, normal_coefficient)
    elif fluid is False or fluid is None:
        law = None
    elif isinstance(fluid, forcing_models.Forcing):
        law = fluid  # a compiled forcing (anguilla.fluids.forcing), e.g. a uniform current
    elif callable(fluid):
        law = fluid
    else:
        raise ValueError(f"fluid = {fluid!r} must be True, False or a force law "
                         "law(x, y, vx, vy, phi, t) -> (Wx, Wy)")
    validation.choice("hydrodynamics", hydrodynamics, HYDRODYNAMICS)
    # a Python force law runs on the reference paths; a compiled forcing in the compiled loop
    user_law = callable(fluid) and not isinstance(fluid, forcing_models.Forcing)
    if isinstance(fluid, forcing_models.Forcing) and hydrodynamics != "resistive":
        raise ValueError(f"hydrodynamics = {hydrodynamics!r} is Lighthill's model in still water; "
                         f"it cannot be combined with fluid = {type(fluid).__name__}(...)")
    # checked whatever the model ('abc' ran with the resistive one), and refused where it would be
    # ignored (midline_swimmer_point(added_mass_coefficient=5.0) returned the default MAS exactly)
    added_mass_coefficient = validation.real("added_mass_coefficient", added_mass_coefficient, 0.0, 10.0)
    if hydrodynamics == "resistive" and added_mass_coefficient != reactive.ADDED_MASS_COEFFICIENT:
        raise ValueError(f"added_mass_coefficient = {added_mass_coefficient!r} applies to the reactive models: give "
                         "hydrodynamics = 'reactive' or 'resistive+reactive' (the resistive model, the default, has "
                         "no added mass)")
    links = None
    if hydrodynamics != "resistive":
        if fluid is not True and not (user_law and hydrodynamics == "resistive+reactive"):
            raise ValueError(f"hydrodynamics = {hydrodynamics!r} needs fluid = True (the water; "
                             f"fluid = {fluid!r} given)")
        for name, value, default in (("prescribed_shape", prescribed_shape, None), ("ends", ends, "free"),
                                     ("softening", softening, False)):
            if value != default:
                raise ValueError(f"{name} = {value!r} cannot be used with hydrodynamics = "
                                 f"{hydrodynamics!r}: the reactive model needs a free rod with free "
                                 "ends (its thrust is the momentum shed at the tail)")
        if method == "sbdf2" and user_law:
            raise ValueError(f"hydrodynamics = {hydrodynamics!r} with a user force law runs on the "
                             "reference path only: give a scipy method, e.g. method = 'Radau'")
        coefficient = validation.real("added_mass_coefficient", added_mass_coefficient, 0.0, 10.0)
        rho_f = validation.real("fluid_density", fluid_density, 0.0, low_open=True)
        links = reactive.LinkModel.for_body(body, rho_f, coefficient)
        if hydrodynamics == "reactive":
            law = None
    t_end = validation.real("t_end", t_end, 0.0, 1.0e5, low_open=True)
    validation.choice("method", method, METHODS)
    if dt is not None:
        if method != "sbdf2" and prescribed_shape is None:
            raise ValueError(f"dt = {dt!r} is the step of method = 'sbdf2'; method = {method!r} "
                             "chooses its own steps from rtol and atol")
        dt = validation.real("dt", dt, 0.0, 0.1, low_open=True)
        # a step count no machine finishes is refused, not started (dt = 1e-9 for 1 s ran for hours)
        if t_end / dt > MAX_FIXED_STEPS:
            raise ValueError(f"dt = {dt!r} would take {t_end / dt:.3g} steps for t_end = {t_end!r} s (at about "
                             f"10 us each at N = 40, {t_end / dt * 1e-5 / 3600:.3g} h): more than {MAX_FIXED_STEPS:.0e}; "
                             f"give dt >= {t_end / MAX_FIXED_STEPS:.3g} s or a shorter t_end")
    output_interval = validation.real("output_interval", output_interval, 0.0, low_open=True)
    if output_interval > t_end:  # named by what the user more likely gave (it blamed output_interval alone)
        raise ValueError(f"t_end = {t_end!r} s is shorter than output_interval = {output_interval!r} s, the interval "
                         "between samples: give a longer t_end (or a smaller output_interval)")
    if (t_end < 1.0 / float(frequency) and not until_converged and prescribed_shape is None
            and fluid is not False and fluid is not None):  # a swimmer: its MAS is asked for
        warnings.warn(f"t_end = {t_end!r} s is shorter than one activation period ({1.0 / float(frequency):.6g} s at "
                      f"{float(frequency):g} Hz): the MAS, a one-period mean speed, and the time to MAS will be NaN; "
                      "run at least one period", AccuracyWarning, stacklevel=4)
    if dt is not None and (prescribed_shape is not None or user_law):
        if abs(round(output_interval / dt) * dt - output_interval) > 1e-9 * output_interval:
            raise ValueError(f"output_interval = {output_interval!r} must be a multiple of dt = {dt!r}")
    if output_interval > 0.125 / frequency:
        raise ValueError(f"output_interval = {output_interval!r} s must resolve the activation period "
                         f"1/frequency = {1.0 / frequency:.4g} s: allowed (0, {0.125 / frequency:.4g}] "
                         "(at least 8 samples per period)")
    validation.boolean("until_converged", until_converged)
    mas_tolerance = validation.real("mas_tolerance", mas_tolerance, 0.0, 1.0, low_open=True)
    validation.choice("ends", ends, ENDS)
    if prescribed_shape is not None:
        for name, value, default in (("method", method, "sbdf2"), ("ends", ends, "free"),
                                     ("softening", softening, False), ("rtol", rtol, None),
                                     ("atol", atol, None)):
            if value != default:
                raise ValueError(f"{name} = {value!r} cannot be used with prescribed_shape = "
                                 f"{prescribed_shape!r} (RK4 on the mass centre at the step dt; "
                                 "the shape is not integrated)")
        if initial_state is not None and (not isinstance(initial_state, dict)
                                          or set(initial_state) != {"com_velocity"}):
            raise ValueError(f"initial_state = {initial_state!r}: with prescribed_shape it must be "
                             "{'com_velocity': (vx, vy)} (m/s)")
    given_scheme, scheme = scheme, None  # scheme becomes the one that runs (None off the SBDF2 loop)
    tol = DEFAULT_RTOL
    if method == "sbdf2" and ends == "free" and prescribed_shape is None:
        if atol is not None:
            raise ValueError(f"atol = {atol!r} is used only by the scipy methods; method = 'sbdf2' "
                             "scales its tolerance rtol by the size of the motion (see simulate)")
        if rtol is not None and dt is not None:
            raise ValueError(f"rtol = {rtol!r} and dt = {dt!r}: give one of them (rtol sets the "
                             "locally error-controlled step, dt a fixed step)")
        if given_scheme is not None:
            validation.choice("scheme", given_scheme, tuple(SCHEMES))
        # what the step options ask for; with none of them, the default: to the tolerance
        scheme = ("fixed" if dt is not None else "adaptive" if rtol is not None else
                  "extrapolated" if coarse_step is not None and tolerance is None else "tolerance")
        if given_scheme is not None and given_scheme != scheme:
            needs = {"fixed": "dt (s)", "adaptive": "rtol"}
            if given_scheme in needs:
                raise ValueError(f"scheme = {given_scheme!r} needs {needs[given_scheme]}")
            if dt is not None or rtol is not None:
                raise ValueError(f"scheme = {given_scheme!r} cannot be used with "
                                 f"{'dt' if dt is not None else 'rtol'} = {dt if dt is not None else rtol!r} "
                                 f"(that is scheme = {scheme!r})")
            scheme = given_scheme
        if tolerance is not None:
            if scheme != "tolerance":
                raise ValueError(f"tolerance = {tolerance!r} is the option of scheme = 'tolerance' (the default); "
                                 f"it cannot be used with scheme = {scheme!r}"
                                 + (f" (chosen by {'dt' if scheme == 'fixed' else 'rtol'})" if scheme in ("fixed", "adaptive") else ""))
            tolerance = validation.real("tolerance", tolerance, MIN_TOLERANCE, MAX_TOLERANCE)
        elif scheme == "tolerance":
            tolerance = DEFAULT_TOLERANCE
        if rtol is not None:
            tol = validation.real("rtol", rtol, 1e-10, 1e-2)
        if coarse_step is not None:
            if scheme not in ("extrapolated", "tolerance"):
                raise ValueError(f"coarse_step = {coarse_step!r} is an option of the default scheme "
                                 "('tolerance') and of scheme = 'extrapolated'; it cannot be given with dt or rtol")
            # the extrapolated scheme rounds it down to a divisor of the output interval; the
            # tolerance scheme also takes multiples of it (its runs are interpolated to the samples)
            coarse_step = validation.real("coarse_step", coarse_step, 1e-7,
                                          output_interval if scheme == "extrapolated" else 0.05 / frequency)
        if max_step is not None and scheme != "adaptive":
            raise ValueError(f"max_step = {max_step!r} is an option of the locally error-controlled "
                             "step (give rtol)")
        # bounds in periods, so that slow swimmers (0.1 Hz) run as fast ones do (a fifth of a period
        # at most: 0.1 s at 2 Hz, the bound this had as a fixed number)
        max_step = validation.real("max_step", 0.05 / frequency if max_step is None else max_step,
                                   1e-7, 0.2 / frequency)
    else:
        for name, value in (("max_step", max_step), ("coarse_step", coarse_step), ("tolerance", tolerance),
                            ("scheme", given_scheme)):
            if value is not None:
                raise ValueError(f"{name} = {value!r} is an option of method = 'sbdf2' with free "
                                 "ends and no prescribed shape")
        rtol = validation.real("rtol", 1e-8 if rtol is None else rtol, 1e-14, 1.0)
        atol = validation.real("atol", 1e-10 if atol is None else atol, 0.0, 1.0, low_open=True)
    # the samples (q and v of every run kept in memory): refuse sizes that cannot fit
    n_samples = int(t_end / output_interval) + 2
    size = n_samples * (body.n_links + 2) * 8 * 2 * (3 if dt is None and rtol is None else 1)
    if size > MAX_SAMPLE_BYTES:
        raise ValueError(f"n_links = {body.n_links}, t_end = {t_end!r} s and output_interval = "
                         f"{output_interval!r} s would keep {size / 2**30:.1f} GiB of samples "
                         f"(allowed up to {MAX_SAMPLE_BYTES / 2**30:.0f} GiB): use fewer links, a "
                         "shorter run or a longer output_interval")
    q0, v0 = _initial_state(body, curvature, None if prescribed_shape else initial_state)
    if prescribed_shape is None:
        _check_resolution(body, curvature, frequency, allow_unreliable)
    if user_law and prescribed_shape is None:
        _check_force_law(fluid, body, q0, v0)
    params = {name: _provenance(value) for name, value in arguments.items()}
    params.update(frequency=frequency, dt=dt, rtol=rtol, atol=atol, scheme=scheme, tolerance=tolerance,
                  max_step=max_step if scheme == "adaptive" else None)

    if prescribed_shape is not None:
        # one period of the profile per wavelength: l / wavelengths of arc length
        profile = profiles.Profile(prescribed_shape, amplitude, length / float(wavelengths))
        com_velocity = (0.0, 0.0)
        if initial_state is not None:
            com_velocity = validation.real_array("initial_state['com_velocity']",
                                                 initial_state.get("com_velocity", (0.0, 0.0)))
            if com_velocity.shape != (2,):
                raise ValueError("initial_state['com_velocity'] must be a pair (vx, vy) in m/s")
            com_velocity = tuple(com_velocity)
        dt = PRESCRIBED_DT if dt is None else dt
        params.update(prescribed_shape=prescribed_shape, dt=dt)
        if abs(max(1, round(output_interval / dt)) * dt - output_interval) > 1e-9 * output_interval:
            raise ValueError(f"output_interval = {output_interval!r} must be a multiple of dt = {dt!r}")
        route = "prescribed"
    else:
        profile, com_velocity = None, (0.0, 0.0)
        if softening and (method != "sbdf2" or ends != "free" or user_law):
            raise ValueError("softening = True is supported with method = 'sbdf2', free ends and "
                             "Taylor's drag or no fluid")
        if ends == "periodic":
            if taper != 0.0 or not body.uniform:
                raise ValueError(f"ends = 'periodic' needs a uniform rod; taper = {taper!r} must be 0")
            route = "periodic"
        elif method != "sbdf2":
            route = "scipy"
        elif user_law:
            if dt is None:
                raise ValueError("a user force law (fluid = callable) runs with a fixed step: give "
                                 "dt (s), or a scipy method (method = 'Radau', ...)")
            route = "python"
        else:
            route = "sbdf2"
    actuation = actuation_models.as_actuation(curvature) if given_actuation is None else given_actuation
    if actuation.closed_loop and softening:
        raise ValueError(f"softening = True cannot be used with activation = {type(actuation).__name__}(...): the "
                         "softening terms (42) are written for a preferred curvature given in time")
    if actuation.closed_loop and route not in ("sbdf2", "scipy"):
        raise ValueError(f"activation = {type(actuation).__name__}(...) reads the body while it swims: "
                         "it runs in the compiled loop (method = 'sbdf2', free ends, Taylor's drag, "
                         "a compiled forcing or no fluid) or on the scipy reference path, not with "
                         + {"python": "a Python force law", "periodic": "periodic ends",
                            "prescribed": "a prescribed shape"}[route])
    # the compiled forcings, summed in the loop: the drag (or the given one), then the reactive model
    forcings = ()
    if isinstance(law, fluid_models.TaylorDrag):
        forcings += (forcing_models.TaylorDragForcing(law),)
    elif isinstance(law, forcing_models.Forcing):
        forcings += (law,)
    if links is not None:
        forcings += (forcing_models.ReactiveForcing(links),)
    # the kernel multiplies this softening fraction per unit |kappa| by |kappa| at every step
    soft = (calcium.softening_fraction(1.0, body.b_joints, body.h, muscle_arm) if softening
            else np.zeros(body.n_links - 1))
    return SetUp(route=route, scheme=scheme, body=body, curvature=curvature, law=law,
                  wave_speed=wave_speed, frequency=frequency, wavelengths=float(wavelengths),
                  t_end=t_end, output_interval=output_interval, dt=dt, tol=tol, max_step=max_step,
                  coarse_step=coarse_step, tolerance=tolerance, until_converged=until_converged,
                  mas_tolerance=mas_tolerance, method=method, rtol=rtol, atol=atol, soft=soft,
                  q0=q0, v0=v0, params=params, profile=profile, com_velocity=com_velocity,
                  allow_unreliable=allow_unreliable,
                  reactive=links, actuation=actuation, forcings=forcings)
