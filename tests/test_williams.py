"""anguilla.lamprey_muscle: Williams' (2010) muscle against an independent implementation, limits and data."""
import numpy as np
import pytest

from anguilla.drives import williams as lm
from anguilla.common import published

PHASES = np.arange(10) / 10
# an independent re-implementation of the fitted model (a helper session's, from the repository's
# equations, scipy LSODA; its residual against the data, 6.3966, matched the stored fit's 6.3956):
# peak P_c (P0) and work (P0 L0) of the second cycle from rest
INDEPENDENT_PEAK = [0.661, 0.751, 0.881, 1.077, 1.244, 1.310, 1.273, 1.126, 0.871, 0.663]
INDEPENDENT_WORK = [0.0440, 0.0490, 0.0376, 0.0126, -0.0259, -0.0621, -0.0821, -0.0709, -0.0298, 0.0175]


@pytest.fixture(scope="module")
def loops():
    return [lm.work_loop(phase) for phase in PHASES]


def test_work_loops_agree_with_an_independent_implementation(loops):
    np.testing.assert_allclose([w.peak_force for w in loops], INDEPENDENT_PEAK, atol=6e-4)
    np.testing.assert_allclose([w.work for w in loops], INDEPENDENT_WORK, atol=6e-5)


def test_work_loops_match_the_lamprey_data_to_the_stated_accuracy(loops):
    data = published.literature("lamprey-muscle-work-loops.json")["by_id"]
    work = np.array([data[f"work_phase_{p:.1f}"]["value"] for p in PHASES])        # uJ / mm^2
    peak = np.array([data[f"peak_force_phase_{p:.1f}"]["value"] for p in PHASES])  # mN / mm^2
    model_work = np.array([w.work for w in loops]) * lm.P0_MN_PER_MM2 * lm.REST_LENGTH_MM
    model_peak = np.array([w.peak_force for w in loops]) * lm.P0_MN_PER_MM2
    # measured: peak force within 2.7 mN/mm^2 (4 % of P0) at every phase, work within 3.2 uJ/mm^2
    # (phase 0.4: -5.1 against -1.9), the same sign at every phase, and the same phases of most
    # positive (0.1) and most negative (0.6) work
    assert np.max(np.abs(model_peak - peak)) < 3.0
    assert np.max(np.abs(model_work - work)) < 3.5
    assert np.all(np.sign(model_work) == np.sign(work))
    assert PHASES[np.argmax(model_work)] == PHASES[np.argmax(work)] == 0.1
    assert PHASES[np.argmin(model_work)] == PHASES[np.argmin(work)] == 0.6


def _isometric(length, t_end=1.0, burst=(0.0, 0.36), parameters=lm.WILLIAMS_2010):
    t = np.linspace(0.0, t_end, 401)
    return lm.isolated(t, lambda _t: (length, 0.0), [burst], parameters)


def test_no_stimulus_no_force_and_calcium_is_conserved():
    quiet = lm.isolated(np.linspace(0, 1, 11), lambda t: (0.95, 0.0), [])
    assert np.all(quiet.force == 0.0) and np.all(quiet.bound_calcium == 0.0)
    run = _isometric(0.95)
    sr = lm.WILLIAMS_2010.calcium_total - run.calcium - run.bound_calcium
    assert np.all(run.calcium >= -1e-9) and np.all(sr >= -1e-9) and np.all(run.bound_calcium <= 1.0)


def test_a_long_isometric_tetanus_settles_to_the_force_length_curve():
    p = lm.WILLIAMS_2010
    for lc in (p.optimal_length, p.optimal_length + 0.1):
        run = _isometric(lc, t_end=3.0, burst=(0.0, 3.0))
        # at rest in length the CE holds its length (l_s -> F / mu, small) and the series element
        # carries P_c: force balance, and P_c = lambda(l_c) Caf with alpha = 1
        assert abs(run.ce_velocity[-1]) < 1e-6
        assert run.series_force[-1] == pytest.approx(run.force[-1], rel=1e-6)
        lam = 1 + p.lambda2 * (run.ce_length[-1] - p.optimal_length) ** 2
        assert run.force[-1] == pytest.approx(lam * run.bound_calcium[-1], rel=1e-9)
    # and the twitch is strongest near the optimal length (force-length)
    peaks = [_isometric(p.optimal_length + d).force.max() for d in (-0.15, 0.0, 0.15)]
    assert peaks[1] > peaks[0] and peaks[1] > peaks[2]


def test_work_dependent_deactivation_lets_the_force_fall_before_the_muscle_is_lengthened():
    off = lm.WILLIAMS_2010.but(km1=0.0)
    without, with_ = lm.work_loop(0.1, parameters=off), lm.work_loop(0.1)
    assert np.all(without.run.deactivation == 1.0) and with_.run.deactivation.max() > 1.5
    # after shortening under load the muscle deactivates (Williams 2010): less force is left when it
    # is stretched again, so less negative work and more net work (measured 0.0490 against 0.0464)
    late = slice(-80, None)  # the last 40 % of the cycle, while the muscle is lengthened
    assert with_.run.force[late].mean() < without.run.force[late].mean()
    assert with_.work > without.work


@pytest.mark.parametrize("call,match", [
    (lambda: lm.isolated([0, 1], lambda t: (1, 0), [(0.5, 0.2)]), r"bursts\[0\] = \(0\.5, 0\.2\) must have off > on"),
    (lambda: lm.isolated([0, 1], lambda t: (1, 0), [(0, 0.5), (0.4, 0.6)]), r"overlaps the previous burst"),
    (lambda: lm.isolated([0, 1], lambda t: (1, 0), [0.3]), r"bursts\[0\] = 0\.3 must be a pair"),
    (lambda: lm.isolated([0, 1], 0.95, []), r"length = 0\.95 must be a callable"),
    (lambda: lm.isolated([1, 0], lambda t: (1, 0), []), r"t must be .* increasing"),
    (lambda: lm.WILLIAMS_2010.but(k1=-1.0), r"k1 = -1\.0 is out of range"),
    (lambda: lm.WILLIAMS_2010.but(lambda2=2.0), r"lambda2 = 2\.0 is out of range"),
    (lambda: lm.work_loop(1.5), r"phase = 1\.5 is out of range"),
    (lambda: lm.work_loop(0.1, samples_per_cycle=4), r"samples_per_cycle = 4 is out of range"),
    (lambda: lm.work_loop(0.1, duty=1.0), r"duty = 1\.0 is out of range"),
    (lambda: lm.isolated([0, 1], lambda t: (1, 0), [], parameters={"k1": 1}), r"parameters = .* must be"),
])
def test_bad_input_is_refused_naming_the_parameter(call, match):
    with pytest.raises(ValueError, match=match):
        call()


@pytest.mark.parametrize("length, match", [
    (lambda t: (np.nan, 0.0), r"length\(0\) = \(nan, 0\.0\) must be finite"),
    (lambda t: (0.1, 0.0), r"length\(0\) gives L = 0\.1 L0, outside \[0\.3, 2\] L0"),
    (lambda t: ("a", 0.0), r"length\(0\) = \('a', 0\.0\) must return a pair"),
    (lambda t: 1.0, r"length\(0\) = 1\.0 must return a pair"),
])
def test_a_length_history_that_is_no_length_is_refused_before_any_work(length, match):
    # a NaN length made the integrator shrink its step forever (it hung)
    with pytest.raises(ValueError, match=match):
        lm.isolated(np.linspace(0.0, 1.0, 201), length, [(0.0, 0.36)])
    with pytest.raises(ValueError, match=r"mean = -1\.0 is out of range"):
        lm.sinusoid(-1.0, 0.05, 1.0, 0.0)
    with pytest.raises(ValueError, match=r"bursts = 5 must be a sequence"):
        lm.isolated(np.linspace(0.0, 1.0, 201), lm.sinusoid(0.92, 0.05, 1.0, 0.0), 5)


@pytest.mark.parametrize("phase", [0.1, 0.6])
def test_slowed_fibres_are_the_same_muscle_in_slower_time(phase):
    # an exact similarity of the model: the work loop at f / factor of the slowed muscle is the
    # original's at f (to the integration's tolerance)
    slow = lm.WILLIAMS_2010.slowed(4.0)
    a = lm.work_loop(phase, frequency=2.0)
    b = lm.work_loop(phase, frequency=0.5, parameters=slow)
    assert b.work == pytest.approx(a.work, rel=1e-5)
    assert b.peak_force == pytest.approx(a.peak_force, rel=1e-5)
    assert lm.SLOW_FIBRES == lm.WILLIAMS_2010.slowed(lm.SLOW_FIBRE_FACTOR)
    # and the factor comes from the eel's two optima, within their ranges
    lit = published.literature("muscle-fibre-types.json")["by_id"]
    fast = lit["eel_fast_power_optimum"]["value"]
    slow_low = min(lit["eel_slow_power_optimum_yellow"]["value"] + lit["eel_slow_power_optimum_silver"]["value"])
    slow_high = max(lit["eel_slow_power_optimum_yellow"]["value"] + lit["eel_slow_power_optimum_silver"]["value"])
    assert fast / slow_high <= lm.SLOW_FIBRE_FACTOR <= fast / slow_low


def test_recruitment_fills_the_slow_fibres_first():
    t = np.linspace(0.0, 2.0, 401)
    length = lm.sinusoid(lm.DATA_MEAN_LENGTH, lm.DATA_AMPLITUDE, 1.0, 0.1)
    bursts = [(0.0, 0.36), (1.0, 1.36)]
    full_slow = lm.isolated(t, length, bursts, lm.SLOW_FIBRES).force
    full_fast = lm.isolated(t, length, bursts, lm.WILLIAMS_2010).force
    low, s_low, f_low = lm.recruited(t, length, bursts, drive=0.1, slow_fraction=0.2)
    assert np.allclose(low, 0.1 * full_slow) and np.all(f_low == 0)
    high, s_high, f_high = lm.recruited(t, length, bursts, drive=0.7, slow_fraction=0.2)
    assert np.allclose(s_high, 0.2 * full_slow) and np.allclose(f_high, 0.5 * full_fast)
    assert np.allclose(lm.recruited(t, length, bursts, drive=1.0, slow_fraction=0.0)[0], full_fast)
    with pytest.raises(ValueError, match=r"drive = 1\.5 is out of range"):
        lm.recruited(t, length, bursts, drive=1.5)
    with pytest.raises(ValueError, match=r"factor = -2\.0 is out of range"):
        lm.WILLIAMS_2010.slowed(-2.0)


# --- the isometric records of the same preparation: the model out of its fit (notebook 5.5, section 2) ---

def test_twitch_times_of_a_closed_form_contraction():
    # F = t e^(-t / tau): peak at tau, half of it where x e^(1 - x) = 1/2 (x = t / tau): 0.2319 and 2.6783
    tau = 0.1
    t = np.linspace(0.0, 2.0, 4001)
    times = lm.twitch_times(t, t * np.exp(-t / tau))
    assert times.peak == pytest.approx(tau * np.exp(-1.0), rel=1e-6)
    assert times.time_to_peak == pytest.approx(tau, abs=5e-4)
    assert times.half_rise == pytest.approx(0.231961 * tau, rel=1e-4)
    assert times.half_relaxation == pytest.approx(2.678347 * tau, rel=1e-4)
    late = lm.twitch_times(t + 5.0, t * np.exp(-t / tau))  # measured from the record's start
    assert late.time_to_peak == pytest.approx(times.time_to_peak, abs=1e-9)
    assert late.half_rise == pytest.approx(times.half_rise, abs=1e-9)
    with pytest.raises(ValueError, match="force must start and end below half its"):
        lm.twitch_times(t, np.ones_like(t))
    with pytest.raises(ValueError, match="one length"):
        lm.twitch_times(t, t[:-1])


def test_the_isometric_records_are_read_as_stored():
    from anguilla.common import published
    rec = published.isometric_twitches()
    assert rec["t"].size == 201 and rec["t"][0] == 0.0 and rec["t"][-1] == 1.0
    assert np.allclose(np.diff(rec["t"]), 0.005)
    assert sorted(rec["force"]) == ["long", "middle", "short"]
    peaks = {k: lm.twitch_times(rec["t"], f).peak for k, f in rec["force"].items()}
    assert peaks == {"short": 0.708, "middle": 0.851, "long": 0.946}  # the file's own maxima
    assert "states no licence" in rec["source"]


def test_the_fewest_samples_allowed_keep_the_work_within_its_stated_accuracy():
    for phase in (0.1, 0.6):
        coarse = lm.work_loop(phase, samples_per_cycle=lm.MIN_SAMPLES_PER_CYCLE).work
        fine = lm.work_loop(phase, samples_per_cycle=2000).work
        assert abs(coarse / fine - 1) < 1e-3  # measured 6.7e-4 and 6.6e-4
