"""anguilla.kinematics: exact synthetic midlines (travelling waves of known wavelength, frequency,
envelope and recoil, with noise), a run of the simulator, and bad input."""
import numpy as np
import pytest

import anguilla
from anguilla.analysis import kinematics

L, LAM, F, U = 0.2, 0.15, 2.0, 0.1


def _wave(n_points=41, t_end=3.0, dt=0.005, envelope=None, s=None, angle=0.0):
    """An eel-like midline swimming along -x (then turned by ``angle``): material points at
    arc-length-like positions s, lateral wave A(s) sin(2 pi (s / lambda - f t)) travelling tailward."""
    s = np.linspace(0, L, n_points) if s is None else s
    t = np.arange(0, t_end, dt)
    A = 0.02 * np.exp(2.0 * (s / L - 1)) if envelope is None else envelope(s)
    T, S = np.meshgrid(t, s, indexing="ij")
    x, y = -U * T + S, A * np.sin(2 * np.pi * (S / LAM - F * T))
    c, sn = np.cos(angle), np.sin(angle)
    return t, c * x - sn * y, sn * x + c * y, A


def test_exact_travelling_wave_is_recovered():
    t, x, y, A = _wave()
    k = kinematics.analyse(t, x, y)
    # frequency estimated from the tail's motion, off the FFT grid
    assert k.frequency == pytest.approx(F, rel=1e-4)
    assert k.periods == 5
    assert k.swimming_speed == pytest.approx(U, rel=1e-9)
    assert abs(np.angle(np.exp(1j * (k.heading - np.pi)))) < 1e-9
    assert k.wavelength == pytest.approx(LAM, rel=1e-6)
    assert k.wave_speed == pytest.approx(F * LAM, rel=1e-4)
    assert k.slip == pytest.approx(U / (F * LAM), rel=1e-4)
    assert k.stride_length == pytest.approx(U / F, rel=1e-4)
    # half the peak-to-peak of a sine sampled 100 times per period: within cos(pi/100) of A
    np.testing.assert_allclose(k.amplitude_envelope, A, rtol=1e-3)
    assert k.tail_amplitude == pytest.approx(0.02, rel=1e-3)
    assert k.strouhal == pytest.approx(2 * F * 0.02 / U, rel=1e-3)
    np.testing.assert_allclose(k.position, np.linspace(0, L, 41), atol=1e-12)
    np.testing.assert_allclose(k.phase, -2 * np.pi * np.linspace(0, L, 41) / LAM, atol=1e-6)
    assert k.axial_recoil < 1e-12


def test_known_frequency_makes_wave_speed_exact_and_direction_does_not_matter():
    t, x, y, _ = _wave(angle=np.radians(37.0))
    k = kinematics.analyse(t, x, y, frequency=F)
    assert k.wave_speed == pytest.approx(F * LAM, rel=1e-9)
    assert abs(np.angle(np.exp(1j * (k.heading - np.pi - np.radians(37.0))))) < 1e-9
    ref = kinematics.analyse(*_wave()[:3], frequency=F)
    for name in ("swimming_speed", "wavelength", "tail_amplitude", "yaw_amplitude", "lateral_recoil"):
        assert getattr(k, name) == pytest.approx(getattr(ref, name), rel=1e-9, abs=1e-15), name


def test_recoil_of_the_mass_centre_is_recovered():
    # one whole wavelength of uniform amplitude sampled at midpoints: its own mean lateral
    # displacement vanishes at every time, so the mass centre's excursion is only what is added
    n = 40
    s = (np.arange(n) + 0.5) * L / n
    t = np.arange(0, 3.0, 0.005)
    T, S = np.meshgrid(t, s, indexing="ij")
    y = 0.01 * np.sin(2 * np.pi * (S / L - F * T)) + 1e-3 * np.sin(2 * np.pi * F * T + 0.3)
    x = -U * T + S + 4e-4 * np.sin(4 * np.pi * F * T)
    k = kinematics.analyse(t, x, y, frequency=F)
    assert k.lateral_recoil == pytest.approx(1e-3, rel=1e-3)
    # 50 samples per period of the 2f axial recoil: half its peak-to-peak within 1 - cos(pi/50)
    assert k.axial_recoil == pytest.approx(4e-4, rel=2.5e-3)


def test_rigid_yaw_is_the_orientation_amplitude():
    # a straight body swimming along -x while turning rigidly by +-0.2 rad about its middle
    t = np.arange(0, 2.0, 0.004)
    s = np.linspace(-L / 2, L / 2, 21)
    theta = 0.2 * np.sin(2 * np.pi * F * t)[:, None]
    x = -U * t[:, None] + s * np.cos(theta)
    y = s * np.sin(theta)
    with pytest.warns(kinematics.KinematicsWarning, match="no travelling wave"):
        k = kinematics.analyse(t, x, y, frequency=F)
    assert np.isnan(k.wavelength) and np.isnan(k.slip)  # a rigid yaw has no body wave
    assert k.yaw_amplitude == pytest.approx(0.2, rel=1e-3)
    assert k.lateral_recoil < 1e-12
    assert k.body_length == pytest.approx(L, rel=1e-12)


def test_noisy_midlines_give_the_quantities_to_stated_accuracy():
    # digitising noise of 1 % of the tail amplitude (0.2 mm) on every coordinate
    t, x, y, _ = _wave()
    rng = np.random.default_rng(12)
    k = kinematics.analyse(t, x + rng.normal(0, 2e-4, x.shape), y + rng.normal(0, 2e-4, y.shape))
    assert k.frequency == pytest.approx(F, rel=1e-3)
    assert k.swimming_speed == pytest.approx(U, rel=1e-2)
    assert k.wavelength == pytest.approx(LAM, rel=1e-2)
    assert k.tail_amplitude == pytest.approx(0.02, rel=5e-2)  # peak-to-peak is biased up by noise


def test_simulation_kinematics_agree_with_the_result():
    res = anguilla.simulate(n_links=20, t_end=4.0)
    k = res.kinematics()
    assert k.swimming_speed == pytest.approx(res.mas * res.wave_speed, rel=1e-9)
    assert k.frequency == 2.0 and k.periods == 1
    assert k.body_length == pytest.approx(0.2, rel=1e-12)   # inextensible links
    # links weighted by their masses: the yaw of SimulationResult.orientation(), up to the
    # removal of the (small) net turn over the period
    assert k.yaw_amplitude == pytest.approx(res.yaw_amplitude(), rel=1e-3)
    # a backward body wave slower than... faster than the swimmer: 0 < slip < 1
    assert 0 < k.slip < 1 and 0.5 * 0.2 < k.wavelength < 1.5 * 0.2
    assert k.position[0] == 0 and k.position[-1] > 0.15
    with pytest.raises(ValueError, match="periods = 9 is out of range"):
        res.kinematics(periods=9)


@pytest.mark.parametrize("change,match", [
    (lambda t, x, y: (t, [list(r) for r in x[:-1]] + [list(x[-1][:-1])], y), "rectangular array"),
    (lambda t, x, y: (t[:30], x[:30], y[:30]), "less than one period"),
    (lambda t, x, y: (t ** 1.01, x, y), "uniformly sampled"),
    (lambda t, x, y: (t, np.where(x == x[5, 5], np.inf, x), y), r"x = inf \(element \(5, 5\)\)"),
    (lambda t, x, y: (t, x, y[:, :-1]), "same shape"),
    (lambda t, x, y: (t[:-1], x, y), "one row per time"),
    (lambda t, x, y: (t, x[:, :3], y[:, :3]), "n_points = 3 is too few"),
    (lambda t, x, y: (t[::-1], x, y), "strictly increasing"),
    (lambda t, x, y: (t[::40], x[::40], y[::40]), "sampled 2.5 times per period"),
])
def test_bad_midlines_are_clear_errors(change, match):
    t, x, y, _ = _wave()
    with pytest.raises(ValueError, match=match):
        kinematics.analyse(*change(t, x, y), frequency=F)


def test_bad_options_are_clear_errors():
    t, x, y, _ = _wave()
    with pytest.raises(ValueError, match="periods = 6 is out of range"):
        kinematics.analyse(t, x, y, frequency=F, periods=6)
    with pytest.raises(ValueError, match="frequency = -1.0 is out of range"):
        kinematics.analyse(t, x, y, frequency=-1.0)
    with pytest.raises(ValueError, match="weights must be 41"):
        kinematics.analyse(t, x, y, frequency=F, weights=np.ones(3))
    still = np.tile(np.linspace(0, L, 41), (len(t), 1))
    with pytest.raises(ValueError, match="does not oscillate"):
        kinematics.analyse(t, still, np.zeros_like(still))


def test_fundamental_and_phase_speed_of_an_exact_wave():
    t = np.arange(0, 1.0 + 1e-12, 0.005)          # two whole periods at 2 Hz, last = first + 2T
    s = np.linspace(0, 0.2, 21)
    delay = 0.3
    values = 3.0 + 2.0 * np.cos(2 * np.pi * (F * t[:, None] - s / LAM) - delay)
    Z = kinematics.fundamental(t, values, F)
    np.testing.assert_allclose(np.abs(Z), 2.0, rtol=1e-12)
    np.testing.assert_allclose(np.angle(Z * np.exp(2j * np.pi * s / LAM)), -delay, atol=1e-12)
    assert kinematics.phase_speed(s, Z, F) == pytest.approx(F * LAM, rel=1e-12)
    back = kinematics.fundamental(t, np.cos(2 * np.pi * (F * t[:, None] + s / LAM)), F)
    assert kinematics.phase_speed(s, back, F) == pytest.approx(-F * LAM, rel=1e-12)
    assert kinematics.phase_speed(s[::-1], Z[::-1], F) == pytest.approx(F * LAM, rel=1e-12)
    with pytest.raises(ValueError, match="one row per time"):
        kinematics.fundamental(t[:-1], values, F)


def test_curvature_waves_of_a_stiff_rod_follow_the_preferred_curvature():
    stiff = anguilla.simulate(n_links=20, t_end=3.0, youngs_modulus=700e6).curvature_waves()
    assert stiff["preferred_wave_speed"] == pytest.approx(0.4, rel=1e-9)   # u = f l
    assert stiff["bending_wave_speed"] == pytest.approx(0.4, rel=1e-4)
    assert abs(stiff["mean_phase_lag"]) < 1e-3
    np.testing.assert_allclose(stiff["actual_amplitude"], stiff["preferred_amplitude"], rtol=2e-2)
    # a soft rod lags its preferred curvature, more than the stiff one
    soft = anguilla.simulate(n_links=20, t_end=3.0, youngs_modulus=0.05e6).curvature_waves()
    assert soft["mean_phase_lag"] > 10 * abs(stiff["mean_phase_lag"])


def test_a_swimmer_holding_station_is_analysed_along_its_body_axis():
    # a flow-tank record: the same wave, the mass centre does not move on average
    t, x, y, A = _wave()
    x = x + U * t[:, None]
    with pytest.warns(kinematics.KinematicsWarning, match="holds station"):
        k = kinematics.analyse(t, x, y)
    assert np.isnan(k.strouhal)  # 2 f A / U has no meaning at U = 0 (it gave 1e16)
    assert k.frequency == pytest.approx(F, rel=1e-4)
    assert k.wavelength == pytest.approx(LAM, rel=1e-6)
    assert k.swimming_speed < 1e-3 and k.slip < 1e-2
    # head-ward (-x), along the mean head-tail chord (tilted by the wave's mean offset, 1.6e-4 rad)
    assert abs(np.angle(np.exp(1j * (k.heading - np.pi)))) < 1e-3
    np.testing.assert_allclose(k.amplitude_envelope, A, rtol=1e-3)


def test_flexion_leads_displacement_as_the_envelope_predicts():
    # constant amplitude: the flexion's fundamental peaks with the displacement (exactly, by
    # symmetry, also at large amplitude)
    t, x, y, _ = _wave(n_points=81, envelope=lambda s: 0.02 + 0 * s)
    k = kinematics.analyse(t, x, y)
    assert np.max(np.abs(k.flexion_lead)) < 1e-3
    # exponential envelope A e^{alpha (s/L - 1)}, small amplitude: arctan(2 A' k / (A k^2 - A'')) / 2 pi
    alpha = 2.0
    t, x, y, _ = _wave(n_points=161, envelope=lambda s: 0.001 * np.exp(alpha * (s / L - 1)))
    k = kinematics.analyse(t, x, y)
    kw = 2 * np.pi / LAM
    expected = np.arctan2(2 * alpha / L * kw, kw**2 - (alpha / L) ** 2) / (2 * np.pi)
    assert expected > 0.05
    np.testing.assert_allclose(k.flexion_lead, expected, rtol=5e-3)
    # its amplitude-weighted mean over the posterior half (and over all but the head's quarter)
    assert k.mean_flexion_lead() == pytest.approx(expected, rel=5e-3)
    assert k.mean_flexion_lead(0.25) == pytest.approx(expected, rel=5e-3)


def test_a_period_that_is_not_a_multiple_of_the_sampling_still_gives_whole_periods():
    # 3 Hz sampled every ms: two periods are 666.7 samples; the window of 666 intervals counts
    t = np.arange(0, 0.667, 0.001)
    s = np.linspace(0, L, 21)
    T, S = np.meshgrid(t, s, indexing="ij")
    x, y = -U * T + S, 0.01 * np.sin(2 * np.pi * (S / LAM - 3.0 * T))
    k = kinematics.analyse(t, x, y, frequency=3.0)
    assert k.periods == 2 and k.wavelength == pytest.approx(LAM, rel=1e-3)
    r = anguilla.simulate(frequency=3.0, n_links=10, t_end=2.0)
    assert r.kinematics(periods=2).periods == 2


def _travelling(periods, fps=100.0, f=2.0):
    t = np.arange(int(round(periods / f * fps)) + 1) / fps
    s = np.linspace(0, L, 21)
    return t, s[None, :] - U * t[:, None], 0.01 * (s / L)[None, :] * np.sin(2 * np.pi * (s / LAM)[None, :] - 2 * np.pi * f * t[:, None])


def test_short_records_give_the_right_frequency_or_are_refused():
    # one period of 2 Hz at 100 fps gave 2.49 Hz, two periods 1.86 Hz (a windowed periodogram's peak)
    for periods in (1.0, 1.5):
        with pytest.raises(ValueError, match=r"spans 1\.?5? periods .* at least 2 are needed .* pass frequency="):
            kinematics.analyse(*_travelling(periods))
    for periods in (2.05, 2.5):
        with pytest.warns(kinematics.KinematicsWarning, match="estimated from"):
            k = kinematics.analyse(*_travelling(periods))
        assert k.frequency == pytest.approx(2.0, rel=1e-6)  # a sinusoid: exact however short
    assert kinematics.analyse(*_travelling(1.0), frequency=2.0).frequency == 2.0


def test_a_midline_given_tail_first_is_refused():
    t, x, y = _travelling(4.0)
    good = kinematics.analyse(t, x, y)
    assert good.wavelength == pytest.approx(LAM, rel=1e-3)
    with pytest.raises(ValueError, match="travels from the last point to the first .* head first"):
        kinematics.analyse(t, x[:, ::-1], y[:, ::-1])


def test_a_standing_wave_has_no_wavelength():
    t = np.arange(201) / 100.0
    s = np.linspace(0, L, 21)
    x = s[None, :] - U * t[:, None]
    y = 0.01 * (s / L)[None, :] * np.sin(2 * np.pi * 2.0 * t)[:, None]  # in phase along the body
    with pytest.warns(kinematics.KinematicsWarning, match="no travelling wave"):
        k = kinematics.analyse(t, x, y)
    assert np.isnan(k.wavelength) and np.isnan(k.wave_speed)  # was -1.1e16 m


def test_unix_timestamps_are_uniform_and_a_missing_coordinate_is_named():
    t, x, y = _travelling(4.0)
    k = kinematics.analyse(1.7e9 + t, x, y)  # video times as Unix timestamps: rounded to 2e-7 s
    assert k.frequency == pytest.approx(2.0, rel=1e-6)
    with pytest.raises(ValueError, match=r"y = None: give the midline's y coordinates"):
        kinematics.analyse(t, x, None)


def test_degenerate_midlines_are_refused_or_give_nan_with_a_reason():
    import warnings

    t, x, y, _ = _wave()
    # coincident points: the flexion there is undefined (it was accepted, with garbage flexion leads)
    x2, y2 = x.copy(), y.copy()
    x2[:, 4], y2[:, 4] = x2[:, 3], y2[:, 3]
    with pytest.raises(ValueError, match=r"points 3 and 4 coincide at t = 0 s"):
        kinematics.analyse(t, x2, y2, frequency=F)
    # drifting tail first (washed back) with a head-to-tail wave: wavelength and slip came out negative
    back = x + 2 * U * t[:, None]
    with pytest.raises(ValueError, match=r"the midline moves tail first"):
        kinematics.analyse(t, back, y, frequency=F)
    # no motion at all: NaN, said why, and no numpy warnings
    still_x = np.tile(np.linspace(0, L, 41), (t.size, 1))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        k = kinematics.analyse(t, still_x, np.zeros_like(still_x), frequency=F)
    assert np.isnan(k.wavelength) and np.isnan(k.wave_speed)
    kinds = {type(w.message) for w in caught}
    assert kinds == {kinematics.KinematicsWarning}, [str(w.message) for w in caught]
    assert any("no lateral motion" in str(w.message) for w in caught)


def test_phase_speed_refuses_what_is_no_wave_along_a_body():
    pos = np.linspace(0, 0.2, 5)
    with pytest.raises(ValueError, match=r"amplitudes\[0\] is not finite"):
        kinematics.phase_speed(pos, np.full(5, np.nan + 0j), 2.0)
    with pytest.raises(ValueError, match=r"amplitudes = \['a'.* must be complex numbers"):
        kinematics.phase_speed(pos, ["a"] * 5, 2.0)
    with pytest.raises(ValueError, match=r"position must be strictly monotonic"):
        kinematics.phase_speed(np.zeros(5), np.ones(5, complex), 2.0)
    with pytest.warns(kinematics.KinematicsWarning, match="the amplitudes are zero"):
        assert np.isnan(kinematics.phase_speed(pos, np.zeros(5), 2.0))


def _wandering(wander=0.15, n_points=41, t_end=3.0, dt=0.004):
    """The exact wave of _wave() carried along a path whose heading wanders slowly (+-wander rad at
    f/6): the mass centre's path turns with the body, the lateral displacement about the body's
    slow axis is A(s) sin(...) at every instant."""
    s = np.linspace(0, L, n_points)
    t = np.arange(0, t_end, dt)
    A = 0.02 * np.exp(2.0 * (s / L - 1))
    psi = wander * np.sin(2 * np.pi * F / 6 * t)
    # the centre moves head first (along -x turned by psi) at speed U
    cx = np.cumsum(-U * np.cos(psi)) * dt
    cy = np.cumsum(-U * np.sin(psi)) * dt
    T, S = np.meshgrid(t, s, indexing="ij")
    along = S - L / 2
    lat = A * np.sin(2 * np.pi * (S / LAM - F * T))
    c, sn = np.cos(psi)[:, None], np.sin(psi)[:, None]
    return t, cx[:, None] + along * c - lat * sn, cy[:, None] + along * sn + lat * c, A


def test_the_heading_frame_follows_a_wandering_heading_and_the_uniform_frame_does_not():
    t, x, y, A = _wandering()
    k = kinematics.analyse(t, x, y, frequency=F)
    assert k.frame == "heading"
    # the lateral excursion about the slow axis is A(s) exactly; the frame is filtered from the
    # midline itself, and the one-period mean passes a wander at f/6 with gain sinc(1/6) = 0.954, so
    # the recovery is approximate: measured envelope error 1.6 mm (8 % of the tail amplitude; 0.6 mm
    # at f/12, 0.4 mm at f/24), tail amplitude 3.5 %, wavelength 0.8 %, speed 1.8e-4
    np.testing.assert_allclose(k.amplitude_envelope, A, rtol=0, atol=0.1 * 0.02)
    assert k.tail_amplitude == pytest.approx(0.02, rel=0.05)
    assert k.wavelength == pytest.approx(LAM, rel=0.01)
    assert k.swimming_speed == pytest.approx(U, rel=1e-3)
    u = kinematics.analyse(t, x, y, frequency=F, frame="uniform")
    # the uniform frame turns the wander into lateral motion: 82 % on the tail amplitude, 77 % on the wavelength
    assert np.max(np.abs(u.amplitude_envelope - A)) > 5 * np.max(np.abs(k.amplitude_envelope - A))
    assert abs(u.tail_amplitude / 0.02 - 1) > 0.3 and abs(u.wavelength / LAM - 1) > 0.3


def test_steady_simulated_swimming_is_the_same_in_both_frames():
    # measured on converged runs over the notebooks' range (B 1-4 cm, 1-2 Hz, 1-2 waves): every
    # quantity within 3e-5 (the tiny axial recoil the largest), the envelope within 1e-9 of the tail amplitude
    res = anguilla.simulate(n_links=20, t_end=12.0)
    names = ("frequency", "swimming_speed", "wavelength", "wave_speed", "slip", "tail_amplitude", "strouhal",
             "yaw_amplitude", "lateral_recoil", "axial_recoil")
    for periods in (1, 3):
        a, b = res.kinematics(periods), res.kinematics(periods, frame="uniform")
        for name in names:
            assert getattr(a, name) == pytest.approx(getattr(b, name), rel=1e-4), (periods, name)
        np.testing.assert_allclose(a.amplitude_envelope, b.amplitude_envelope, rtol=0, atol=1e-8 * b.tail_amplitude)


def test_a_turning_run_differs_between_the_frames():
    # a steady turn (a mean curvature, notebook 4.3.1): the uniform frame counts the circle as lateral motion
    straight = anguilla.simulate(n_links=20, t_end=8.0).kinematics(3)
    res = anguilla.simulate(n_links=20, t_end=8.0, mean_curvature=2.0)
    a, b = res.kinematics(3), res.kinematics(3, frame="uniform")
    assert abs(a.heading_change) > 0.3   # the body turns by more than 17 deg over the three periods
    assert a.tail_amplitude == pytest.approx(straight.tail_amplitude, rel=0.25)
    assert b.tail_amplitude > 1.5 * a.tail_amplitude


def test_per_cycle_quantities_of_an_exact_wave():
    t, x, y, A = _wave()
    k = kinematics.analyse(t, x, y, frequency=F)
    c = k.cycles
    assert len(c) in (k.periods - 1, k.periods)   # partial cycles at the window's ends left out
    assert np.all(np.diff(c.start) > 0) and np.all(c.end > c.start)
    np.testing.assert_allclose(c.frequency, F, rtol=1e-3)
    np.testing.assert_allclose(c.tail_amplitude, 0.02, rtol=2e-3)
    np.testing.assert_allclose(c.amplitude_envelope, np.tile(A, (len(c), 1)), rtol=2e-3)
    np.testing.assert_allclose(c.wavelength, LAM, rtol=1e-3)
    np.testing.assert_allclose(c.swimming_speed, U, rtol=1e-3)
    np.testing.assert_allclose(c.strouhal, 2 * F * 0.02 / U, rtol=3e-3)
    np.testing.assert_allclose(c.slip, U / (F * LAM), rtol=3e-3)
    assert c.mean_and_spread("frequency")[1] < 1e-3 * F
    assert k.wavelength_between(0.5, 1.0) == pytest.approx(LAM, rel=1e-6)
    assert k.wavelength_between(0.0, 0.5) == pytest.approx(LAM, rel=1e-6)
    assert "per cycle (n = " in k.summary()
    with pytest.raises(ValueError, match="hold no segment"):
        k.wavelength_between(0.5, 0.5)


def test_missing_points_are_interpolated_or_refused_by_frame():
    t, x, y, _ = _wave()
    full = kinematics.analyse(t, x, y, frequency=F)
    x2, y2 = x.copy(), y.copy()
    x2[100:102, 40] = np.nan          # the tail lost for two frames
    y2[300, 10] = np.nan
    with pytest.warns(kinematics.KinematicsWarning, match=r"interpolated .*point 10 in frame 300; point 40 in frames 100-101"):
        k = kinematics.analyse(t, x2, y2, frequency=F)
    assert k.tail_amplitude == pytest.approx(full.tail_amplitude, rel=1e-3)
    x3 = x.copy()
    x3[200:205, 7] = np.nan
    with pytest.raises(ValueError, match=r"point 7 is missing \(NaN\) in frames 200-204 .* more than 3 consecutive"):
        kinematics.analyse(t, x3, y, frequency=F)
    y3 = y.copy()
    y3[:2, :] = np.nan
    with pytest.raises(ValueError, match=r"frames 0-1 .* at the record's first frame.*\(keep from frame 2\)"):
        kinematics.analyse(t, x, y3, frequency=F)
    x4 = x.copy()
    x4[-1, 3] = np.nan
    with pytest.raises(ValueError, match=r"point 3 is missing \(NaN\) in frame 599 .* last frame"):
        kinematics.analyse(t, x4, y, frequency=F)


def test_a_dropped_frame_is_named():
    t, x, y, _ = _wave()
    keep = np.ones(t.size, bool)
    keep[250] = False
    with pytest.raises(ValueError, match=r"the step from frame 249 to 250 \(t = 1\.245 to 1\.255 s\) is 0\.01 s .* dropped"):
        kinematics.analyse(t[keep], x[keep], y[keep], frequency=F)


def test_the_fishmechr_lamprey_trial_agrees_with_fishmechr_in_the_heading_frame():
    from anguilla.common import published

    trial = published.lamprey_trial()
    assert trial.t.size == 78 and trial.x.shape == (78, 20) and not np.isnan(trial.x).any()
    ref = published.literature("fishmechr-lamprey-reference.json")["by_id"]
    k = kinematics.analyse(trial.t, trial.x, trial.y, weights=trial.width, posterior_from=0.2)
    L_ = k.body_length
    assert L_ == pytest.approx(ref["body_length"]["value"], rel=0.01)
    # against fishmechr's own functions, as its vignette runs them (per-frame axis) -- measured
    # differences 3.1 % (frequency), 3.2 % (wavelength), 5.5 % (tail amplitude per cycle); the two
    # fishmechr settings differ from each other by 2 %, 7 % and 13 %
    assert k.frequency == pytest.approx(ref["frequency_vignette"]["value"], rel=0.05)
    assert k.wavelength / L_ == pytest.approx(ref["wavelength_vignette"]["value"], rel=0.05)
    assert np.mean(k.cycles.wavelength) / L_ == pytest.approx(ref["wavelength_vignette"]["value"], rel=0.05)
    assert np.mean(k.cycles.tail_amplitude) / L_ == pytest.approx(ref["tail_amplitude_vignette"]["value"], rel=0.12)
    assert len(k.cycles) == 4
    # the uniform frame: a wavelength about twice fishmechr's, and a tail amplitude (over the window) twice its per-cycle one
    u = kinematics.analyse(trial.t, trial.x, trial.y, weights=trial.width, frame="uniform")
    assert u.wavelength / L_ > 1.7 * ref["wavelength_vignette"]["value"]
    assert u.tail_amplitude / L_ > 1.5 * ref["tail_amplitude_vignette"]["value"]


def test_frame_and_posterior_options_are_checked():
    t, x, y, _ = _wave()
    with pytest.raises(ValueError, match=r"frame = 'fixed' is not one of 'heading', 'uniform'"):
        kinematics.analyse(t, x, y, frequency=F, frame="fixed")
    with pytest.raises(ValueError, match=r"posterior_from = 1\.0 is out of range"):
        kinematics.analyse(t, x, y, frequency=F, posterior_from=1.0)


def test_a_steady_turn_is_followed_to_the_ends_of_the_record():
    # the exact wave carried round a circle of radius 1 L (heading turning at 0.5 rad/s): the frame's
    # ends follow the turn (extended along straight lines they erred by 2.3 mm, 11 % of the tail
    # amplitude); measured envelope error 1.2e-5 m, wavelength 2e-4, speed 2e-6
    s = np.linspace(0, L, 41)
    dt = 0.004
    t = np.arange(0, 3.0, dt)
    A = 0.02 * np.exp(2.0 * (s / L - 1))
    psi = 0.5 * t
    cx, cy = np.cumsum(-U * np.cos(psi)) * dt, np.cumsum(-U * np.sin(psi)) * dt
    T, S = np.meshgrid(t, s, indexing="ij")
    lat = A * np.sin(2 * np.pi * (S / LAM - F * T))
    c, sn = np.cos(psi)[:, None], np.sin(psi)[:, None]
    x, y = cx[:, None] + (S - L / 2) * c - lat * sn, cy[:, None] + (S - L / 2) * sn + lat * c
    k = kinematics.analyse(t, x, y, frequency=F)
    np.testing.assert_allclose(k.amplitude_envelope, A, rtol=0, atol=1e-4)
    assert k.wavelength == pytest.approx(LAM, rel=2e-3)
    assert k.swimming_speed == pytest.approx(U, rel=1e-4)
    assert k.heading_change == pytest.approx(0.5 * (k.window[1] - k.window[0]), rel=1e-2)


def test_cycles_do_not_depend_on_where_the_samples_fall_and_holding_station_gives_nan():
    # 10.3 samples per period: a cycle bounded at the tail's peaks put the peak sample in one cycle or
    # the next (amplitudes off by up to 5 %); bounded at the crossings of the mean each cycle holds
    # both excursions, so the amplitude is that of the samples (within 1 - cos(pi / 10.3) = 4.6 %)
    t, x, y, _ = _wave(dt=1 / (10.3 * F), t_end=4.0)
    k = kinematics.analyse(t, x, y, frequency=F)
    np.testing.assert_allclose(k.cycles.tail_amplitude, 0.02, rtol=0.047)
    shifted = kinematics.analyse(t[:-1], x[:-1], y[:-1], frequency=F)
    common = min(len(k.cycles), len(shifted.cycles))
    np.testing.assert_allclose(shifted.cycles.tail_amplitude[-common + 1:], k.cycles.tail_amplitude[-common + 1:],
                               rtol=0.047)
    # station holding: the window's Strouhal number is NaN with a warning, and so are the cycles'
    t, x, y, _ = _wave()
    held = x + U * t[:, None]
    with pytest.warns(kinematics.KinematicsWarning, match="holds station"):
        h = kinematics.analyse(t, held, y, frequency=F)
    assert np.isnan(h.strouhal) and np.all(np.isnan(h.cycles.strouhal)) and np.all(np.isnan(h.cycles.slip))
    with pytest.raises(ValueError, match=r"posterior_from = 0\.99 leaves no segment behind it"):
        kinematics.analyse(t, x, y, frequency=F, posterior_from=0.99)


# --- waves tracked event by event (the EMG's onsets, the curvature's zero crossings) -------------

def test_level_crossings_are_interpolated_between_samples():
    t = np.linspace(0.0, 1.0, 101)
    values = np.stack([t - 0.333, 0.5 - t, np.sin(2 * np.pi * 2 * t + 0.1)], axis=1)
    rising = kinematics.level_crossings(t, values, 0.0, "rising")
    falling = kinematics.level_crossings(t, values, 0.0, "falling")
    both = kinematics.level_crossings(t, values, 0.0, "both")
    assert rising[0] == pytest.approx([0.333], abs=1e-12) and falling[0].size == 0  # linear: exact
    assert falling[1] == pytest.approx([0.5], abs=1e-12) and rising[1].size == 0
    exact = np.arange(1, 5) / 4.0 - 0.1 / (4 * np.pi)  # sin(4 pi t + 0.1) = 0: rising at even n, falling at odd
    assert both[2] == pytest.approx(exact, abs=2e-5)  # linear interpolation of a sine: O(dt^3) at a zero
    assert rising[2] == pytest.approx(exact[1::2], abs=2e-5) and falling[2] == pytest.approx(exact[::2], abs=2e-5)


def test_a_wave_of_any_shape_is_tracked_at_its_speed():
    # u = g(f t - s / c f) for a periodic g that is far from a sine: its events move at c exactly, and
    # each event is fitted separately (a wave that starts between samples)
    f, c = 2.0, 0.31
    t = np.arange(0.0, 2.0, 2e-4)
    s = np.linspace(0.02, 0.18, 17)
    theta = 2 * np.pi * (f * t[:, None] - f * s[None, :] / c)
    u = np.tanh(4 * np.cos(theta)) + 0.4 * np.cos(2 * theta + 0.3)
    speed, speeds = kinematics.crossing_wave_speed(t, s, kinematics.level_crossings(t, u, 0.0))
    assert speeds.size >= 6 and speed == pytest.approx(c, rel=1e-6) and np.allclose(speeds, c, rtol=1e-5)
    # an accelerating wave is reported per event; an event lost at one point is dropped, the others kept
    crossings = kinematics.level_crossings(t, u, 0.0, "rising")
    lost = np.argmin(np.abs(crossings[8] - crossings[0][1] - (s[8] - s[0]) / c))  # the 2nd event's, at s[8]
    crossings[8] = np.delete(crossings[8], lost)
    kept = kinematics.crossing_wave_speed(t, s, crossings)[1]
    assert kept.size == kinematics.crossing_wave_speed(t, s, kinematics.level_crossings(t, u, 0.0, "rising"))[1].size - 1
    # no events, or too few to set a following distance: NaN, not a guess
    assert np.isnan(kinematics.crossing_wave_speed(t, s, [np.array([0.1])] * s.size)[0])
    # events outside the sampled times are left out
    late = [np.concatenate([c, c[-1:] + 10.0]) for c in crossings]
    assert kinematics.crossing_wave_speed(t, s, late)[1].size == kept.size


def test_a_wave_too_coarsely_sampled_is_not_mis_paired():
    # a sine at 1 m/s, points 0.3 and 0.45 periods of delay apart: following by the nearest event would pair
    # a crossing with the previous wave's (speeds of -4 and -9 m/s); here such a wave is not resolved (NaN),
    # and one finely sampled is; rising and falling crossings are separate kinds, never paired together
    f, c = 1.0, 1.0
    t = np.arange(0.0, 6.0, 1e-3)
    for delay, resolved in ((0.02, True), (0.2, True), (0.3, False), (0.45, False)):
        s = np.arange(6) * delay * c / f
        u = np.sin(2 * np.pi * (f * t[:, None] - f * s[None, :] / c))
        rise, fall = (kinematics.level_crossings(t, u, 0.0, way) for way in ("rising", "falling"))
        speed, speeds = kinematics.crossing_wave_speed(t, s, rise, fall)
        if resolved:
            assert speed == pytest.approx(c, rel=1e-5) and speeds.size >= 8
        else:
            assert np.isnan(speed) or speed == pytest.approx(c, rel=1e-5)  # never a wrong speed
    # an extra event at one point is claimed at most once: the speeds stay exact
    s = np.linspace(0.0, 0.1, 11)
    u = np.sin(2 * np.pi * (t[:, None] - s[None, :]))
    rise = kinematics.level_crossings(t, u, 0.0, "rising")
    rise[5] = np.sort(np.concatenate([rise[5], rise[5][2:3] + 0.004]))
    speed, speeds = kinematics.crossing_wave_speed(t, s, rise)
    assert np.allclose(speeds, 1.0, rtol=2e-3) and speeds.size >= 4


@pytest.mark.parametrize("call, match", [
    (lambda: kinematics.level_crossings([0, 1], np.zeros((3, 2))), r"values has shape \(3, 2\)"),
    (lambda: kinematics.level_crossings([0, 0], np.zeros((2, 2))), r"t must be strictly increasing"),
    (lambda: kinematics.level_crossings([0, 1], np.zeros((2, 2)), direction="up"), r"direction = 'up'"),
    (lambda: kinematics.crossing_wave_speed([0, 1], [0.2, 0.1], [[], []]), r"position = \[0\.2, 0\.1\] must be strictly increasing"),
    (lambda: kinematics.crossing_wave_speed([0, 1], [0.1, 0.2], [[]]), r"crossings has 1 arrays of event times: one per"),
    (lambda: kinematics.crossing_wave_speed([0, 1], [0.1, 0.2], [[0.1], [np.nan]]), r"crossings\[1\] = nan"),
    (lambda: kinematics.crossing_wave_speed([0, 1], [0.1, 0.2], 5), r"crossings = 5 must be a list of arrays"),
    (lambda: kinematics.crossing_wave_speed([0, 1], [0.1, 0.2], "ab"), r"crossings = 'ab' must be a list of arrays"),
    (lambda: kinematics.crossing_wave_speed([0, 1], [0.1, 0.2], [[0.5, 0.1], [0.2]]), r"crossings\[0\] must be sorted"),
    (lambda: kinematics.crossing_wave_speed([0, 1], [0.1, 0.2]), r"give at least one list of event times"),
    (lambda: kinematics.level_crossings(np.zeros((2, 2)), np.zeros((2, 2))), r"t has shape \(2, 2\): it must be one-dimensional"),
])
def test_bad_crossing_input_is_a_clear_error(call, match):
    with pytest.raises(ValueError, match=match):
        call()
