"""The open stepper's seams: actuations that read the body, and forcings (anguilla.drives.actuation,
anguilla.fluids.forcing, anguilla.rod._kernels.run)."""
import numba
import numpy as np
import pytest

import anguilla
from anguilla.rod import _kernels
from anguilla.shapes import curvature as act
from anguilla.drives import actuation
from anguilla.fluids import forcing, resistive

SHORT = dict(n_links=20, t_end=1.0)


def _sine(**kw):
    return act.SineCurvature(0.025, 0.2, frequency=2.0, **kw)


def test_the_explicit_sine_actuation_is_the_default_drive_exactly():
    a = anguilla.simulate(**SHORT)
    b = anguilla.simulate(activation=actuation.SineActuation(_sine()), **SHORT)
    assert np.array_equal(a.phi, b.phi) and a.mas == b.mas


def test_feedback_with_a_slow_gain_is_the_open_loop_drive_to_first_order_in_1_over_tau():
    open_loop = anguilla.simulate(**SHORT)
    diffs = []
    for tau in (1e3, 1e4):
        r = anguilla.simulate(activation=actuation.CurvatureFeedback(_sine(), target=1.0, time_constant=tau),
                              **SHORT)
        # the gain grows as roughly (1 - rms/target) t / tau; the MAS by about twice that
        g = r.actuation_state[-1, 0]
        assert 0 < abs(g) < 2 * SHORT["t_end"] / tau * 30
        diffs.append(abs(r.mas - open_loop.mas))
    assert diffs[1] < diffs[0] / 5  # the difference is proportional to 1/tau


def _measured_rms(res, periods=1):
    sl = res.last_periods(periods)
    kappa = np.diff(res.phi[sl], axis=-1) / res.body.h
    return float(np.mean(np.sqrt(np.mean(kappa**2, axis=-1))))


@pytest.mark.parametrize("ask", [0.8, 1.2])
def test_curvature_feedback_reaches_a_target_above_or_below_the_open_loop_bending(ask):
    drive = _sine()
    kw = dict(n_links=20, t_end=4.0, viscosity=1e-2)
    open_loop = anguilla.simulate(activation=actuation.SineActuation(drive), **kw)
    target = ask * _measured_rms(open_loop)
    closed = anguilla.simulate(activation=actuation.CurvatureFeedback(drive, target, 0.1), **kw)
    assert abs(_measured_rms(closed) / target - 1) < 2e-3
    # the gain fell to bend less, or rose to bend more
    assert np.sign(closed.actuation_state[-1, 0]) == np.sign(ask - 1)


def test_closed_loop_agrees_with_the_scipy_reference_at_the_exact_state():
    fb = actuation.CurvatureFeedback(_sine(), target=30.0, time_constant=0.2)
    kw = dict(n_links=12, t_end=0.6)
    ref = anguilla.simulate(activation=fb, method="DOP853", rtol=1e-11, atol=1e-13, **kw)
    errors = []
    for coarse in (1e-3, 5e-4):  # the default's coarse step at 2 Hz, then halved
        compiled = anguilla.simulate(activation=fb, coarse_step=coarse, **kw)
        errors.append(np.max(np.abs(compiled.actuation_state[:, 0] - ref.actuation_state[:, 0])))
        # the default's contract holds for the MAS of a closed loop too
        assert abs(compiled.mas / ref.mas - 1) < 1e-3
    assert errors[0] < 2e-5 * np.max(np.abs(ref.actuation_state))
    assert errors[1] < errors[0] / 4  # and the gain converges to the reference (Richardson: ~k^3)


@pytest.mark.filterwarnings("ignore::anguilla.simulator.simulation.AccuracyWarning")  # dt is coarse on purpose
def test_the_actuation_state_converges_at_second_order():
    fb = actuation.CurvatureFeedback(_sine(), target=30.0, time_constant=0.2)
    kw = dict(n_links=12, t_end=0.4)
    g = [anguilla.simulate(activation=fb, dt=dt, **kw).actuation_state[-1, 0] for dt in (4e-4, 2e-4, 1e-4)]
    ratio = (g[0] - g[1]) / (g[1] - g[2])
    assert 3.5 < ratio < 4.5, ratio


def test_energy_balance_holds_with_the_curvature_the_closed_loop_used():
    fb = actuation.CurvatureFeedback(_sine(), target=30.0, time_constant=0.2)
    res = anguilla.simulate(activation=fb, n_links=20, t_end=2.0)
    open_loop = anguilla.simulate(n_links=20, t_end=2.0)
    # the balance (35) closes as well as the open loop's: the diagnostics read kappa_pref from the run
    assert abs(res.energetics().balance_residual) < 3 * abs(open_loop.energetics().balance_residual) + 1e-4
    kappa, rate = res.preferred_curvature()
    gain = 1 + res.actuation_state[:, 0]
    evaluate = _sine().prepare(res.body.s_joints)
    expected = gain[-1] * evaluate(res.t[-1])[0]  # the kernel interpolates kappa0 (error ~1e-12)
    np.testing.assert_allclose(kappa[-1], expected, rtol=0, atol=1e-10 * np.max(np.abs(expected)))


@numba.njit
def _user_kernel(t, state, kappa, kappa_rate, params, state_rate, preferred, preferred_rate, d_kappa, d_rate):
    # a user's open-loop drive, defined outside the library (not cached): the sine's, halved
    actuation.sine_kernel(t, state, kappa, kappa_rate, params, state_rate, preferred, preferred_rate, d_kappa, d_rate)
    for j in range(preferred.shape[0]):
        preferred[j] *= 0.5
        preferred_rate[j] *= 0.5


class _Halved(actuation.Actuation):
    kernel = _user_kernel

    def __init__(self, curvature):
        self.inner, self.frequency = actuation.SineActuation(curvature), curvature.frequency
        # the rod starts at rest in the shape of the curvature it is driven with
        self.curvature = act.CallableCurvature(lambda s, t: 0.5 * curvature(s, t))

    def parameters(self, body, t_start, t_stop, reach):
        return self.inner.parameters(body, t_start, t_stop, reach)


def test_a_users_actuation_runs_in_the_same_compiled_loop():
    before = len(_kernels.run.signatures)
    mine = anguilla.simulate(activation=_Halved(_sine()), **SHORT)
    assert len(_kernels.run.signatures) <= max(before, 1)  # no new compilation of the loop
    ref = anguilla.simulate(activation=lambda s, t: 0.5 * _sine()(s, t), **SHORT)
    np.testing.assert_allclose(mine.phi[-1], ref.phi[-1], rtol=1e-8, atol=1e-10)


def test_a_kernel_of_the_wrong_signature_is_refused_naming_it():
    @numba.njit
    def wrong(t, state):
        return t

    class Bad(actuation.Actuation):
        kernel = wrong

    with pytest.raises(TypeError, match=r"Bad\.kernel \(wrong\) does not compile for the signature"):
        anguilla.simulate(activation=_with_curvature(Bad()), **SHORT)
    with pytest.raises(TypeError, match="must be a numba.njit function"):
        _kernels.KernelPointer(lambda t: t, actuation.SIGNATURE, "Mine")


def _with_curvature(a):
    a.curvature, a.frequency = _sine(), 2.0
    a.parameters = lambda body, t0, t1, reach: np.zeros(1)
    return a


def test_closed_loop_actuations_are_refused_where_they_cannot_run():
    fb = actuation.CurvatureFeedback(_sine(), target=30.0, time_constant=0.2)
    with pytest.raises(ValueError, match="reads the body while it swims"):
        anguilla.simulate(activation=fb, ends="periodic", t_end=0.1)
    with pytest.raises(ValueError, match=r"target = -1\.0 is out of range"):
        actuation.CurvatureFeedback(_sine(), target=-1.0, time_constant=0.2)


USER_CELL = '''
import numba, numpy as np, anguilla
from anguilla import activation, actuation, _kernels

@numba.njit
def scaled_kernel(t, state, kappa, kappa_rate, params, state_rate, preferred, preferred_rate, d_kappa, d_rate):
    # the paper's sine, scaled by params[0]
    actuation.sine_kernel(t, state, kappa, kappa_rate, params[1:], state_rate, preferred, preferred_rate,
                          d_kappa, d_rate)
    for j in range(preferred.shape[0]):
        preferred[j] *= params[0]
        preferred_rate[j] *= params[0]

class Scaled(actuation.Actuation):
    kernel = scaled_kernel
    def __init__(self, curvature, gain):
        self.frequency, self.gain = curvature.frequency, gain
        self.curvature = activation.CallableCurvature(lambda s, t: gain * curvature(s, t))
        self.sine = actuation.SineActuation(curvature)
    def parameters(self, body, t_start, t_stop, reach):
        return np.concatenate([[self.gain], self.sine.parameters(body, t_start, t_stop, reach)])

sine = activation.SineCurvature(0.025, 0.2)
mine = anguilla.simulate(activation=Scaled(sine, 0.7), n_links=20, t_end=1.0)
ref = anguilla.simulate(activation=lambda s, t: 0.7 * sine(s, t), n_links=20, t_end=1.0)
print("loop compilations", len(_kernels.run.signatures), "agree", bool(abs(mine.mas / ref.mas - 1) < 1e-8))
'''


def test_an_actuation_written_in_a_notebook_cell_runs_in_the_compiled_loop(tmp_path):
    import nbformat
    from nbclient import NotebookClient
    from nbformat.v4 import new_code_cell, new_notebook

    from anguilla.collection import reproduce

    nb = new_notebook(cells=[new_code_cell(USER_CELL)])
    NotebookClient(nb, timeout=300, kernel_name="python3", startup_timeout=reproduce.KERNEL_START_TIMEOUT,
                   resources={"metadata": {"path": str(tmp_path)}}).execute()
    text = "".join(o.get("text", "") for o in nb.cells[0].outputs)
    # one compilation of the loop for the user's uncached actuation and the library's table alike,
    # and the same swimmer as the library's path for that curvature
    assert "loop compilations 1 agree True" in text, text


def test_a_rate_reflex_is_the_body_with_more_damping_when_treated_implicitly():
    # kappa_pref = kappa_sine - c kappa_t: the moment EI (kappa - kappa_pref) gains EI c kappa_t,
    # exactly a joint damping EI c more than the body's (c = 0.01 s is 27 times delta / EI)
    c = 0.01
    reflex = anguilla.simulate(activation=actuation.RateReflex(_sine(), c), **SHORT)
    body = reflex.body
    damped = anguilla.simulate(damping=float(body.delta[0] + body.EI[0] * c), **SHORT)
    assert np.max(np.abs(reflex.phi - damped.phi)) < 1e-10 * np.max(np.abs(damped.phi))
    assert abs(reflex.mas / damped.mas - 1) < 1e-10
    # and with a gain of zero the reflex is the paper's drive exactly
    zero = anguilla.simulate(activation=actuation.RateReflex(_sine(), 0.0), **SHORT)
    assert np.array_equal(zero.phi, anguilla.simulate(**SHORT).phi)


@numba.njit
def _explicit_reflex(t, state, kappa, kappa_rate, params, state_rate, preferred, preferred_rate, d_kappa, d_rate):
    actuation.sine_kernel(t, state, kappa, kappa_rate, params[1:], state_rate, preferred, preferred_rate,
                          d_kappa, d_rate)
    for j in range(preferred.shape[0]):
        preferred[j] -= params[0] * kappa_rate[j]  # the same reflex, its d_rate not given


class _ExplicitReflex(actuation.RateReflex):
    kernel = _explicit_reflex


def test_the_same_reflex_left_explicit_blows_up_and_the_failure_names_the_drive():
    with pytest.raises(anguilla.SimulationError,
                       match=r"non-finite .* \(drive: _ExplicitReflex\(gain=0\.01\); forcings: TaylorDragForcing; "
                             r"the fastest bending then at joint \d+ of \d+"):
        anguilla.simulate(activation=_ExplicitReflex(_sine(), 0.01), **SHORT)


def test_a_rate_reflex_that_would_undo_the_bodys_damping_is_refused_naming_the_limit():
    # kappa_pref = kappa_sine - c kappa_t adds EI c to the joints' damping delta: c < -delta/EI is negative damping
    body = anguilla.simulate(n_links=10, t_end=0.6).body
    limit = float(np.min(body.delta / body.EI))
    with pytest.raises(ValueError, match=r"gain = -0\.05 s makes the joints' damping delta \+ EI gain negative .* "
                                         r"allowed gain >= -min\(delta / EI\) = -0\.000363"):
        anguilla.simulate(activation=actuation.RateReflex(_sine(), -0.05), n_links=10, t_end=0.6)
    # just inside the limit it runs (the water damps too)
    res = anguilla.simulate(activation=actuation.RateReflex(_sine(), -0.9 * limit), n_links=10, t_end=0.6)
    assert np.all(np.isfinite(res.phi))


def test_the_protocols_worked_example_runs_exactly_as_printed():
    # the module docstring's user actuation, extracted and run as a user would paste it into a cell
    import textwrap

    from anguilla.drives import actuation as actuation_module
    doc = actuation_module.__doc__
    start = doc.index("run exactly as printed by")
    block = doc[doc.index("::\n", start) + 3:doc.index("runs compiled like the built-in ones")]
    namespace = {}
    exec(compile(textwrap.dedent(block), "actuation-docstring-example", "exec"), namespace)
    result = namespace["result"]
    assert np.all(np.isfinite(result.phi)) and result.t[-1] == pytest.approx(2.0)
    assert result.mas > 0.05  # it swims, head first


@numba.njit
def _nan_kernel(t, state, kappa, kappa_rate, params, state_rate, preferred, preferred_rate, d_kappa, d_rate):
    for j in range(preferred.shape[0]):
        preferred[j] = params[0] * np.nan


class _NanDrive(actuation.Actuation):
    kernel = _nan_kernel

    def parameters(self, body, t_start, t_stop, reach):
        return np.ones(1)


def test_a_user_actuation_is_checked_against_the_protocol_when_simulate_receives_it():
    # no .curvature: named, with what to give; a kernel that writes NaN: named, with the output and the joint;
    # no parameters(): named; parameters() with a NaN: named
    with pytest.raises(ValueError, match=r"activation = _NanDrive\(\.\.\.\) has no \.curvature"):
        anguilla.simulate(activation=_NanDrive(), **SHORT)
    nan_drive = _NanDrive()
    nan_drive.curvature = _sine()
    with pytest.raises(ValueError, match=r"its kernel _nan_kernel wrote preferred\[0\] = nan at t = 0"):
        anguilla.simulate(activation=nan_drive, **SHORT)

    class NoParameters(actuation.Actuation):
        kernel = actuation.sine_kernel
        curvature = _sine()

    with pytest.raises(ValueError, match=r"NoParameters\(\.\.\.\) does not define parameters"):
        anguilla.simulate(activation=NoParameters(), **SHORT)
    bad_params = _NanDrive()
    bad_params.curvature = _sine()
    bad_params.parameters = lambda body, t0, t1, reach: np.array([1.0, np.inf])
    with pytest.raises(ValueError, match=r"parameters\(\) returned a non-finite value at index 1"):
        anguilla.simulate(activation=bad_params, **SHORT)
